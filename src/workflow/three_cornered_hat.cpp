#include "resotherm/workflow/three_cornered_hat.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "record_json.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/rate_input.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

std::array<std::string, 3> hat_columns(std::string_view text) {
  const std::vector<std::string> names = column_names(text, "--cols");
  if (names.size() != 3) throw RequestError("--cols needs three column names: ab,bc,ca");
  return {names[0], names[1], names[2]};
}

namespace {

// ab + bc + ca = (a − b) + (b − c) + (c − a) = 0 for pairwise differences:
// columns whose sum scatters more than the largest of them (one column given
// three times, a sign flipped, another unit's record) are not the hat's
// input. Means removed (a constant offset is no stability), missing samples
// skipped.
void require_closure(const std::vector<RateRecord>& rec, const std::string& input) {
  const std::size_t n = rec[0].y.size();
  if (rec[1].y.size() != n || rec[2].y.size() != n) return;  // the hat names that
  std::array<long double, 4> mean{}, square{};
  std::size_t count = 0;
  const auto values = [&](std::size_t i) {
    const double x[3] = {rec[0].y[i], rec[1].y[i], rec[2].y[i]};
    return std::array<double, 4>{x[0], x[1], x[2], x[0] + x[1] + x[2]};
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = values(i);
    if (std::isnan(v[3])) continue;
    for (int k = 0; k < 4; ++k) mean[k] += v[k];
    ++count;
  }
  if (count < 2) return;
  for (auto& m : mean) m /= static_cast<long double>(count);
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = values(i);
    if (std::isnan(v[3])) continue;
    for (int k = 0; k < 4; ++k) square[k] += (v[k] - mean[k]) * (v[k] - mean[k]);
  }
  const double largest = std::sqrt(static_cast<double>(std::max({square[0], square[1], square[2]}) / count));
  const double sum = std::sqrt(static_cast<double>(square[3] / count));
  if (sum > largest)
    throw io::DataError(fmt::format(
        "{}: columns '{}', '{}', '{}' do not close: as pairwise differences a − b, b − c, c − a their sum is about "
        "0, here its RMS is {:.4g}, above the largest column's {:.4g} (check the order and the signs of --cols)",
        io::shown_path(input), io::printable(rec[0].column, 64), io::printable(rec[1].column, 64),
        io::printable(rec[2].column, 64), sum, largest));
}

}  // namespace

HatAnalysis analyse_hat(const HatRequest& request) {
  HatAnalysis h;
  h.request = request;
  const analysis::TauSpec spec = analysis::parse_tau_spec(request.taus);  // RequestError "taus: ..."
  if (analysis::is_time_interval_error(request.stat))
    throw RequestError(fmt::format("{} is not a variance: the hat needs one", analysis::name(request.stat)));
  std::vector<RateRecord> rec =
      read_rate_input(request.source, {request.columns.begin(), request.columns.end()});
  for (const RateRecord& r : rec) require_varying(r);
  require_closure(rec, rec[0].path);
  h.n_samples = rec[0].y.size();
  try {
    h.hat = analysis::three_cornered_hat(rec[0].y, rec[1].y, rec[2].y, rec[0].tau0_s, spec, request.stat);
  } catch (const io::DataError& e) {
    throw io::DataError(fmt::format("{}: {}", rec[0].path, e.what()));
  }
  h.record = std::move(rec[0]);
  h.record.y = {};
  return h;
}

namespace {
const char* unit_names[3] = {"a", "b", "c"};
}

std::string hat_json(const HatAnalysis& h) {
  nlohmann::json j = provenance_json(h.record, h.n_samples);
  j["column"] = h.request.columns;
  j["stat"] = std::string(analysis::name(h.request.stat));
  j["taus"] = h.request.taus;
  j["tau_s"] = h.hat.tau_s;
  j["m"] = h.hat.m;
  j["n_terms"] = h.hat.pairs[0].n_terms;
  const char* pair_names[3] = {"ab", "bc", "ca"};
  for (int k = 0; k < 3; ++k) {
    j["pairs"][pair_names[k]] = h.hat.pairs[k].deviation;
    // null where the estimate is negative (the variance says by how much)
    j["units_deviation"][unit_names[k]] = h.hat.deviation[k];
    j["units_variance"][unit_names[k]] = h.hat.variance[k];
  }
  j["negative_variances"] = [&] {
    std::size_t n = 0;
    for (const auto& v : h.hat.variance)
      for (double x : v) n += x < 0;
    return n;
  }();
  j["units"] = {{"tau_s", "s"}, {"deviation", h.record.unit_label()}, {"variance", h.record.unit_label() + "^2"}};
  return io::json_text(j) + "\n";
}

std::string hat_text(const HatAnalysis& h) {
  const auto& c = h.request.columns;
  std::string out = fmt::format("three-cornered hat ({}) of a = ({}), b, c from columns {} (a-b), {} (b-c), {} (c-a) in {}\n",
                                analysis::name(h.request.stat), h.record.unit_label(), c[0], c[1], c[2],
                                h.record.path);
  out += fmt::format("{} samples, tau0 = {:.6g} s (from {})\n", h.n_samples, h.record.tau0_s, h.record.tau0_source);
  out += fmt::format("{:>14}  {:>10}  {:>13}  {:>13}  {:>13}\n", "tau_s", "m", "sigma_a", "sigma_b", "sigma_c");
  bool negative = false;
  for (std::size_t i = 0; i < h.hat.m.size(); ++i) {
    out += fmt::format("{:>14.6g}  {:>10}", h.hat.tau_s[i], h.hat.m[i]);
    for (int u = 0; u < 3; ++u) {
      const double v = h.hat.variance[u][i];
      if (v < 0) {
        negative = true;
        out += fmt::format("  {:>13}", fmt::format("neg {:.2e}", v));
      } else {
        out += fmt::format("  {:>13.6e}", h.hat.deviation[u][i]);
      }
    }
    out += "\n";
  }
  if (negative)
    out += "neg: a negative variance estimate (shown): that unit is too quiet against the others' scatter at this tau\n";
  return out;
}

}  // namespace resotherm::workflow
