#include "resotherm/report/limits.hpp"

#include <cmath>
#include <cstdio>

namespace resotherm::report {

namespace {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

const char* status_word(Verdict::Status status) noexcept {
  switch (status) {
    case Verdict::Status::pass: return "PASS";
    case Verdict::Status::fail: return "FAIL";
    case Verdict::Status::not_measured: break;
  }
  return "NOT MEASURED";
}

Verdict judge(const io::Limit& limit, std::optional<double> value, const std::string& unit) {
  Verdict v;
  v.quantity = limit.quantity;
  const std::string u = unit.empty() ? "" : " " + unit;
  std::string bounds;
  if (limit.min && limit.max) bounds = "within " + number_text(*limit.min) + " … " + number_text(*limit.max) + u;
  else if (limit.min) bounds = "≥ " + number_text(*limit.min) + u;
  else bounds = "≤ " + number_text(*limit.max) + u;
  if (!value || !std::isfinite(*value)) {
    v.status = Verdict::Status::not_measured;
    v.line = limit.quantity + ": not measured in this report (limit " + bounds + ")";
    return v;
  }
  const bool ok = (!limit.min || *value >= *limit.min) && (!limit.max || *value <= *limit.max);
  v.status = ok ? Verdict::Status::pass : Verdict::Status::fail;
  v.line = limit.quantity + " = " + number_text(*value) + u + (ok ? ", " : ", not ") + bounds;
  return v;
}

}  // namespace resotherm::report
