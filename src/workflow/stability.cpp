#include "resotherm/workflow/stability.hpp"

#include <fmt/core.h>

#include <utility>

#include "record_json.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/workflow/rate_input.hpp"

namespace resotherm::workflow {

StabilityAssessment assess_stability(const RateSource& source, double tau_s) {
  return assess_stability(std::move(read_rate_input(source, {source.column})[0]), tau_s);
}

StabilityAssessment assess_stability(RateRecord record, double tau_s) {
  StabilityAssessment s;
  s.record = std::move(record);
  try {
    s.result = analysis::bias_stability(s.record.y, s.record.tau0_s, {.tau_s = tau_s});
  } catch (const io::DataError& e) {
    throw io::DataError(fmt::format("{}: column '{}': {}", s.record.path, s.record.column, e.what()));
  }
  s.record.y = {};
  return s;
}

std::string stability_json(const StabilityAssessment& s) {
  const analysis::BiasStability& b = s.result;
  const std::string unit = s.record.unit_label();
  nlohmann::json j = provenance_json(s.record, b.n_samples);
  j["mean"] = b.mean;
  j["stability"] = b.stability;
  j["tau_s"] = b.tau_s;
  j["n_windows"] = b.n_windows;
  j["samples_per_window"] = b.samples_per_window;
  j["units"] = {{"mean", unit}, {"stability", unit}, {"tau_s", "s"}};
  j["definition"] = "1 sigma (n-1) of the means of consecutive non-overlapping tau windows";
  return io::json_text(j) + "\n";
}

std::string stability_text(const StabilityAssessment& s) {
  const analysis::BiasStability& b = s.result;
  const std::string unit = s.record.unit_label();
  std::string out = fmt::format("bias stability of column '{}' in {}\n", s.record.column, s.record.path);
  out += fmt::format("  bias (mean)      {:.9g} {}\n", b.mean, unit);
  out += fmt::format("  stability        {:.6g} {} (1 sigma, n-1, of {} non-overlapping tau = {:g} s averages)\n",
                     b.stability, unit, b.n_windows, b.tau_s);
  out += fmt::format("  samples          {} at tau0 = {:.6g} s (from {}), {} per window\n", b.n_samples,
                     s.record.tau0_s, s.record.tau0_source, b.samples_per_window);
  return out;
}

}  // namespace resotherm::workflow
