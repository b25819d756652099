#include "resotherm/report/noise_tables.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "significant_digits.hpp"

namespace resotherm::report {

namespace {

// σ(τ) of a deviation curve at any τ in its range, interpolated on log-log
// axes (NaN outside it).
double sigma_at(const analysis::DeviationResult& d, double tau_s) {
  const auto& t = d.tau_s;
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    if (tau_s >= t[i] && tau_s <= t[i + 1] && d.deviation[i] > 0 && d.deviation[i + 1] > 0) {
      const double w = std::log(tau_s / t[i]) / std::log(t[i + 1] / t[i]);
      return std::exp((1 - w) * std::log(d.deviation[i]) + w * std::log(d.deviation[i + 1]));
    }
  if (!t.empty() && tau_s == t.back()) return d.deviation.back();
  return std::nan("");
}

// A term read before compensation where the compensated run's σ over the
// same τ is less than half of it: the slope there is the thermal drift that
// compensation removed (a true noise term would remain), so it is not
// reported as that term (a drift looks like rate random walk or ramp).
constexpr double drift_ratio = 2.0;
bool drift_dominated(const analysis::ParameterReading& r, const AllanCurve& before, const AllanCurve& after) {
  if (!r.found) return false;
  const double tau = std::sqrt(r.tau_min_s * r.tau_max_s);
  const double b = sigma_at(before.dev, tau), a = sigma_at(after.dev, tau);
  return std::isfinite(a) && std::isfinite(b) && a > 0 && b > drift_ratio * a;
}

std::string floor_factor_text() { return fmt::format("{}", analysis::bias_instability_floor_factor); }

}  // namespace

DeviationCurve deviation_curve(const std::string& label, const AllanCurve& a) {
  DeviationCurve c{label, a.dev.tau_s, a.dev.deviation, a.ci.ci_low, a.ci.ci_high};
  if (c.lower.size() != c.tau_s.size()) c.lower.clear(), c.upper.clear();
  return c;
}

void add_slope_lines(DeviationFigureInput& fig, const AllanCurve& a, const std::string& which) {
  if (!a.noise) return;
  using analysis::NoiseTerm;
  const double tau_lo = a.dev.tau_s.front(), tau_hi = a.dev.tau_s.back();
  for (const NoiseTerm term : analysis::noise_terms) {
    const analysis::ParameterReading& r = analysis::reading(*a.noise, term);
    if (!r.found) continue;
    const std::string name =
        term == NoiseTerm::quantization        ? "Q, slope −1"
        : term == NoiseTerm::angle_random_walk ? "N, slope −1/2"
        : term == NoiseTerm::bias_instability  ? "B, flat floor " + floor_factor_text() + "·B"
        : term == NoiseTerm::rate_random_walk  ? "K, slope +1/2"
                                               : "R, slope +1";
    const double read_tau_s = analysis::reading_tau_s(term);
    auto sigma = [&](double tau) { return analysis::slope_line_deviation(term, r.line_value, tau); };
    // Drawn a little past the region, so the line reads as a line.
    const double from = std::max(tau_lo, r.tau_min_s / 2.0), to = std::min(tau_hi, r.tau_max_s * 2.0);
    SlopeLine line{which + ": " + name + (read_tau_s > 0 ? fmt::format(" (read at τ = {} s)", read_tau_s) : ""),
                   {from, to}, {sigma(from), sigma(to)}, 0.0, 0.0};
    if (read_tau_s >= tau_lo && read_tau_s <= tau_hi) {
      line.mark_tau_s = read_tau_s;
      line.mark_deviation = sigma(read_tau_s);
    }
    fig.slopes.push_back(line);
  }
}

std::vector<NoiseRow> noise_rows(const AllanCurve& allan_before, const AllanCurve& allan_after, const std::string& unit,
                                 bool deg_per_hour) {
  using analysis::NoiseTerm;
  const analysis::NoiseParameters before = allan_before.noise.value_or(analysis::NoiseParameters{});
  const analysis::NoiseParameters after = allan_after.noise.value_or(analysis::NoiseParameters{});
  auto cell = [](const analysis::ParameterReading& r, double scale) {
    return r.found ? sig(r.value * scale) : std::string("not seen");
  };
  auto range = [](const analysis::ParameterReading& r) {
    return r.found ? sig(r.tau_min_s, 3) + " – " + sig(r.tau_max_s, 3) : std::string("");
  };
  auto read_at = [](NoiseTerm t) { return fmt::format("σ at τ = {} s", analysis::reading_tau_s(t)); };
  std::vector<NoiseRow> rows;
  for (const NoiseTerm term : analysis::noise_terms) {
    const auto& b = analysis::reading(before, term);
    const auto& a = analysis::reading(after, term);
    if (!b.found && !a.found) continue;
    NoiseRow row{term, "", "", "", "", range(a)};
    switch (term) {
      case NoiseTerm::quantization: row.name = "Q, quantization (slope −1)", row.unit = unit + "·s"; break;
      case NoiseTerm::angle_random_walk:
        row.name = "N, angle random walk (slope −½, " + read_at(term) + ")", row.unit = unit + "·√s";
        break;
      case NoiseTerm::bias_instability:
        row.name = "B, bias instability (flat minimum / " + floor_factor_text() + ")", row.unit = unit;
        break;
      case NoiseTerm::rate_random_walk:
        row.name = "K, rate random walk (slope +½, " + read_at(term) + ")", row.unit = unit + "/√s";
        break;
      case NoiseTerm::rate_ramp: row.name = "R, rate ramp (slope +1)", row.unit = unit + "/s"; break;
    }
    const double scale = deg_per_hour ? analysis::deg_per_hour_factor(term) : 1.0;
    if (deg_per_hour) row.unit = std::string(analysis::deg_per_hour_unit(term));
    row.before = drift_dominated(b, allan_before, allan_after) ? "drift-dominated" : cell(b, scale);
    row.after = cell(a, scale);
    rows.push_back(std::move(row));
  }
  return rows;
}

Table noise_table(const std::vector<NoiseRow>& rows) {
  Table t;
  t.caption = "Noise parameters from the Allan deviation (IEEE Std 952 Annex C)";
  t.header = {"parameter", "before", "after", "unit", "τ range after (s)"};
  for (const auto& r : rows) t.rows.push_back({r.name, r.before, r.after, r.unit, r.tau_range});
  if (t.rows.empty()) t.rows.push_back({"(no term showed a region of its slope)", "", "", "", ""});
  t.note = "Values from the combined fit of all terms that showed (σ² = Σ terms); “not seen”: no region of that "
           "slope within the τ range of the run. “drift-dominated”: before compensation, σ over that "
           "term's τ range is more than " + sig(drift_ratio, 2) + "× the compensated σ there, so the slope is the "
           "thermal drift that compensation removes, not that noise term.";
  return t;
}

Table noise_fit_table(const NoiseFitInput& in, const std::string& unit) {
  const auto& before = in.before;
  const auto& after = in.after;
  Table t;
  if (!before && !after) return t;
  t.caption = "Noise model fitted to the whole Allan variance curve, with 95 % intervals";
  t.header = {"term", "before [95 %]", "after [95 %]", "unit", "τ range after (s)"};
  for (std::size_t i = 0; i < analysis::noise_term_count; ++i) {
    const analysis::NoiseTerm term = analysis::noise_terms[i];
    const double k = in.factor[i] > 0 ? in.factor[i] : 1.0;
    auto cell = [&](const std::optional<NoiseFitRecord>& a) {
      if (!a) return std::string("no fit");
      if (!a->shows[i]) return std::string("does not show");
      const auto& f = a->fit[term];
      return sig(f.value * k) + " [" + sig(f.low * k) + ", " + sig(f.high * k) + "]";
    };
    const bool shows = (before && before->shows[i]) || (after && after->shows[i]);
    if (!shows) continue;
    std::string range;
    if (after && after->shows[i]) {
      const auto& f = after->fit[term];
      range = sig(f.tau_min_s, 3) + " – " + sig(f.tau_max_s, 3) + " (" + std::to_string(f.points) + " τ)";
    }
    std::string term_name(analysis::name(term));
    std::replace(term_name.begin(), term_name.end(), '_', ' ');
    t.rows.push_back({std::string(analysis::symbol(term)) + ", " + term_name, cell(before), cell(after), in.unit[i],
                      range});
  }
  // The curve's minimum: the datasheet's "in-run bias stability".
  auto minimum = [&](const std::optional<NoiseFitRecord>& a) {
    return a ? sig(a->minimum.sigma) + " at τ = " + sig(a->minimum.tau_s, 3) + " s" : std::string("no fit");
  };
  t.rows.push_back({"σ_min, the curve's minimum", minimum(before), minimum(after), unit, ""});
  t.note = "Generalised least squares of the IEEE Std 952 model on the octave overlapping Allan variance with "
           "the estimates' covariance, non-negative terms (what `resotherm noise` reports); a term shows where it "
           "holds its share of the model's variance at one τ at least. Beside the slope-line table above, which "
           "reads each term on its own region.";
  return t;
}

Table allan_table(const AllanCurve& before, const AllanCurve& after, const std::string& unit) {
  Table at;
  at.caption = "Overlapping Allan deviation (NIST SP 1065 eq. (10))";
  at.header = {"τ (s)", "before (" + unit + ")", "after (" + unit + ")", "after, 68.3 % interval (" + unit + ")",
               "terms"};
  const auto& dr = before.dev;
  const auto& dc = after.dev;
  for (std::size_t i = 0; i < dr.tau_s.size() && i < dc.tau_s.size(); ++i)
    at.rows.push_back({sig(dc.tau_s[i]), sig(dr.deviation[i]), sig(dc.deviation[i]),
                       i < after.ci.ci_low.size() ? sig(after.ci.ci_low[i]) + " … " + sig(after.ci.ci_high[i]) : "",
                       std::to_string(dc.n_terms[i])});
  at.note = "Octave τ. Intervals: χ² with the equivalent degrees of freedom of Greenhall and Riley (2003) for the "
            "noise type identified at each τ (lag-1 autocorrelation), as Stable32 computes them.";
  return at;
}

}  // namespace resotherm::report
