#include "resotherm/workflow/allan_analysis.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "record_json.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/analysis/gap_resistant_deviation.hpp"
#include "resotherm/analysis/noise_identification.hpp"
#include "resotherm/analysis/time_interval_error.hpp"
#include "resotherm/workflow/rate_input.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {
namespace {

struct TermInfo {
  const char* key;
  const char* symbol;
  const char* unit_suffix;     // after the rate's unit, seconds-based
  const char* deg_unit;        // customary unit when the rate is in °/h
};

constexpr std::array<TermInfo, 5> term_info{{
    {"quantization", "Q", "*s", "deg"},
    {"angle_random_walk", "N", "*sqrt(s)", "deg/sqrt(h)"},
    {"bias_instability", "B", "", "deg/h"},
    {"rate_random_walk", "K", "/sqrt(s)", "deg/h/sqrt(h)"},
    {"rate_ramp", "R", "/s", "deg/h^2"},
}};

std::array<const analysis::ParameterReading*, 5> readings(const analysis::NoiseParameters& p) {
  return {&p.quantization_u_s, &p.angle_random_walk_u_rts, &p.bias_instability_u, &p.rate_random_walk_u_per_rts,
          &p.rate_ramp_u_per_s};
}

std::array<analysis::ParameterReading, 5> deg_readings(const analysis::NoiseParameters& p) {
  const auto d = analysis::in_deg_per_hour(p);
  return {d.quantization_deg, d.angle_random_walk_deg_per_rth, d.bias_instability_deg_per_h,
          d.rate_random_walk_deg_per_h_per_rth, d.rate_ramp_deg_per_h2};
}

std::string rate_unit(const model::RateUnitLabel& unit) {
  return unit == model::RateUnitLabel{} ? "unit" : model::suffix(unit);
}

// Indices of the points nearest to octave spacing (τ ratio ≥ 2 − 1e-9
// between kept points): dense grids (--taus dense, all) would make the
// local slopes of IEEE 952's reading pure noise.
std::vector<std::size_t> octave_subset(const std::vector<double>& tau_s) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < tau_s.size(); ++i)
    if (keep.empty() || tau_s[i] >= 2 * tau_s[keep.back()] * (1 - 1e-9)) keep.push_back(i);
  return keep;
}

}  // namespace

std::vector<analysis::NoiseEstimate> identify_adev_noise(const analysis::CentredPhase& y, analysis::Statistic stat,
                                                         std::span<const std::size_t> m) {
  // Every τ identified on its own (one sweep over the sums for all of them):
  // a τ's α, edf and interval do not depend on which other τ were asked for.
  if (stat != analysis::Statistic::theo1) return analysis::identify_noise(y, m, analysis::noise_id_options(stat));
  // Thêo1 at m looks at τ = 0.75·m·τ0: identify there.
  std::vector<std::size_t> at_tau;
  for (std::size_t v : m) at_tau.push_back(std::max<std::size_t>(1, 3 * v / 4));
  auto noise = analysis::identify_noise(y, at_tau, analysis::noise_id_options(stat));
  for (std::size_t i = 0; i < m.size(); ++i) noise[i].m = m[i];
  return noise;
}

AdevUncertainty adev_uncertainty(std::vector<analysis::NoiseEstimate> noise, const analysis::DeviationResult& r,
                                 std::size_t n_samples, double confidence, bool gapped) {
  AdevUncertainty u;
  u.noise = std::move(noise);
  if (gapped) {
    const std::vector<double> none(r.m.size(), std::numeric_limits<double>::quiet_NaN());
    u.ci = {confidence, none, none, none};
  } else {
    u.ci = analysis::confidence_intervals(r, analysis::alphas(u.noise), n_samples, confidence);
  }
  // IEEE 952's formulas are those of the Allan variance (gradev's too).
  const bool allan = r.statistic == analysis::Statistic::oadev || r.statistic == analysis::Statistic::adev ||
                     r.statistic == analysis::Statistic::gradev;
  if (!allan) return u;
  analysis::DeviationResult curve;
  curve.statistic = r.statistic;
  curve.tau0_s = r.tau0_s;
  for (std::size_t i : octave_subset(r.tau_s)) {
    // A gapped record's τ without a term (NaN), or σ = 0 (a record of
    // period 2 at even m): no power law to read there.
    if (!(r.deviation[i] > 0) || !std::isfinite(r.deviation[i])) continue;
    curve.m.push_back(r.m[i]);
    curve.tau_s.push_back(r.tau_s[i]);
    curve.deviation.push_back(r.deviation[i]);
    curve.n_terms.push_back(r.n_terms[i]);
  }
  if (curve.tau_s.size() >= 3) u.params = analysis::read_noise_parameters(curve);
  return u;
}

namespace {

// Adds alpha, alpha_method, edf, ci_low, ci_high, confidence and
// noise_parameters to j.
void add_uncertainty_json(nlohmann::json& j, const AdevUncertainty& u, const model::RateUnitLabel& unit) {
  nlohmann::json alpha = nlohmann::json::array(), method = nlohmann::json::array();
  for (const auto& e : u.noise) {
    alpha.push_back(e.alpha);
    method.push_back(analysis::noise_method_name(e.method));
  }
  j["alpha"] = alpha;
  j["alpha_method"] = method;
  j["edf"] = u.ci.edf;
  j["ci_low"] = u.ci.ci_low;
  j["ci_high"] = u.ci.ci_high;
  j["confidence"] = u.ci.confidence;
  if (!u.params) return;
  nlohmann::json np;
  np["method"] =
      "IEEE Std 952-1997 Annex C: region where the local log-log slope is within 0.2 of the term's; "
      "value from a combined weighted fit of the variances, slope_line_value from a fixed-slope line";
  const auto r = readings(*u.params);
  const auto d = deg_readings(*u.params);
  for (std::size_t k = 0; k < term_info.size(); ++k) {
    const auto& t = term_info[k];
    nlohmann::json e;
    e["symbol"] = t.symbol;
    e["found"] = r[k]->found;
    if (r[k]->found) {
      e["value"] = r[k]->value;
      e["slope_line_value"] = r[k]->line_value;
      e["unit"] = rate_unit(unit) + t.unit_suffix;
      e["tau_min_s"] = r[k]->tau_min_s;
      e["tau_max_s"] = r[k]->tau_max_s;
      e["points"] = r[k]->points;
      if (unit.unit == core::RateUnit::deg_per_h) {
        e["value_customary"] = d[k].value;
        e["unit_customary"] = t.deg_unit;
      }
    }
    np[t.key] = e;
  }
  j["noise_parameters"] = np;
}

}  // namespace

std::string noise_parameter_text(const AdevUncertainty& u, const model::RateUnitLabel& unit) {
  if (!u.params) return "";
  std::string out = "IEEE Std 952 noise parameters (combined fit; tau range where the slope shows):\n";
  const auto r = readings(*u.params);
  const auto d = deg_readings(*u.params);
  for (std::size_t k = 0; k < term_info.size(); ++k) {
    const auto& t = term_info[k];
    if (!r[k]->found) {
      out += fmt::format("  {} {:<18} not seen\n", t.symbol, t.key);
      continue;
    }
    out += fmt::format("  {} {:<18} {:.4g} {}{}", t.symbol, t.key, r[k]->value, rate_unit(unit), t.unit_suffix);
    if (unit.unit == core::RateUnit::deg_per_h) out += fmt::format(" = {:.4g} {}", d[k].value, t.deg_unit);
    out += fmt::format("   (tau {:.3g} .. {:.3g} s, {} points)\n", r[k]->tau_min_s, r[k]->tau_max_s, r[k]->points);
  }
  return out;
}

const char* long_name(analysis::Statistic s) { return analysis::statistic_info(s).long_name.data(); }

const char* name(InputKind k) noexcept { return k == InputKind::angle ? "angle" : "rate"; }

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string deviation_unit(const AllanAnalysis& a, analysis::Statistic s) {
  if (analysis::statistic_info(s).unit_times_s) return a.phase_unit;
  return a.rate_unit;
}

// The angle column x[0..N] as the rate record (x_{i+1} − x_i)/τ0, in place.
void angle_to_rate(std::vector<double>& x, double tau0_s) {
  if (x.size() < 2) throw io::DataError("an angle column needs at least 2 points");
  for (std::size_t i = 0; i + 1 < x.size(); ++i) x[i] = (x[i + 1] - x[i]) / tau0_s;
  x.pop_back();
}

// The longest run of present angles x[b], x[b + k], x[b + 2k], ... for the
// smallest stride k ≥ 2 (up to max_stride) that has one of 3 points (2 rates).
struct StridedRun {
  std::size_t stride = 0, begin = 0, points = 0;
};

StridedRun longest_strided_run(const std::vector<double>& x, std::size_t max_stride) {
  for (std::size_t k = 2; k <= max_stride; ++k) {
    StridedRun at_k;
    for (std::size_t o = 0; o < k; ++o)
      for (std::size_t i = o, run = 0, start = o; i < x.size(); i += k) {
        if (std::isnan(x[i])) {
          run = 0;
          start = i + k;
        } else if (++run > at_k.points) {
          at_k = {k, start, run};
        }
      }
    if (at_k.points >= 3) return at_k;
  }
  return {};
}

// analyse_record for a record with missing samples: gradev only.
void analyse_gapped(AllanAnalysis& a, const analysis::TauSpec& spec) {
  const std::vector<double>& v = a.record.y;
  const bool angle = a.request.kind == InputKind::angle;
  GapSummary& g = a.gaps;
  g.missing = analysis::count_missing(v);
  g.missing_cells = a.record.missing_cells;
  g.filled_samples = a.record.filled_samples;
  g.first_line = a.record.first_missing_line;
  if (a.request.stat != analysis::Statistic::gradev)
    throw io::DataError(fmt::format(
        "{}: column '{}': {} missing {} ({} empty or NaN cells, {} filled in for gaps of the time column), the "
        "first here: only --stat gradev takes a gapped record; {} needs every sample",
        a.record.first_missing_at.empty() ? fmt::format("{}:{}", io::shown_path(a.record.path), g.first_line)
                                          : a.record.first_missing_at,
        a.record.first_missing_column.empty() ? a.record.column : a.record.first_missing_column, g.missing,
        angle ? "angles" : "samples", g.missing_cells, g.filled_samples, analysis::name(a.request.stat)));
  if (angle && v.size() < 3) throw io::DataError(fmt::format("{}: an angle column needs at least 3 points", a.record.path));
  a.n_samples = angle ? v.size() - 1 : v.size();
  const double tau0 = a.record.tau0_s;
  std::vector<std::size_t> m;
  try {
    m = analysis::averaging_factors(spec, analysis::Statistic::gradev, a.n_samples, tau0);
  } catch (const io::DataError& e) {
    throw io::DataError(fmt::format("{}: {}", a.record.path, e.what()));
  }
  a.rounded_taus = analysis::off_grid_taus(spec, analysis::Statistic::gradev, tau0);
  if (!(a.request.confidence > 0 && a.request.confidence < 1))
    throw RequestError("the confidence must be in (0, 1)");
  const auto t0 = std::chrono::steady_clock::now();
  a.deviation = analysis::gap_resistant_deviation(angle ? analysis::GapInput::phase : analysis::GapInput::rate, v,
                                                  tau0, m);
  a.timings.deviation_s = seconds_since(t0);
  // The rates (NaN where a sample or either angle is missing): their mean,
  // and the noise type from the longest stretch without a gap.
  std::vector<double> rates(v);
  if (angle) angle_to_rate(rates, tau0);
  long double total = 0.0L;
  for (double r : rates)
    if (!std::isnan(r)) total += r;
  a.mean = static_cast<double>(total / static_cast<long double>(rates.size() - analysis::count_missing(rates)));
  const analysis::Stretch s = analysis::longest_present_stretch(rates);
  g.stretch_begin = s.begin;
  g.stretch_end = s.end;
  const auto t1 = std::chrono::steady_clock::now();
  if (s.end - s.begin < 2) {
    // Angles: the rates over k τ0 may be there when no rate over τ0 is (a
    // term needs x[i], x[i+m], x[i+2m] only); α from those, at m/k.
    const StridedRun run = angle ? longest_strided_run(v, 64) : StridedRun{};
    if (run.points < 3)
      throw io::DataError(fmt::format("{}: column '{}': no two consecutive samples present: no noise type to identify",
                                      io::shown_path(a.record.path), a.record.column));
    const std::size_t k = run.stride;
    std::vector<double> strided;
    for (std::size_t j = 0; j + 1 < run.points; ++j)
      strided.push_back((v[run.begin + (j + 1) * k] - v[run.begin + j * k]) / (static_cast<double>(k) * tau0));
    std::vector<std::size_t> m_strided;
    for (std::size_t mi : m) m_strided.push_back(std::max<std::size_t>(1, (mi + k / 2) / k));
    const analysis::CentredPhase phase = analysis::centred_phase(strided, static_cast<double>(k) * tau0);
    auto noise = identify_adev_noise(phase, analysis::Statistic::gradev, m_strided);
    for (std::size_t i = 0; i < m.size(); ++i) noise[i].m = m[i];
    g.stretch_begin = run.begin;
    g.stretch_end = run.begin + (run.points - 1) * k + 1;
    g.stretch_stride = k;
    a.uncertainty = adev_uncertainty(std::move(noise), a.deviation, a.n_samples, a.request.confidence, true);
    a.timings.noise_s = seconds_since(t1);
    return;
  }
  const analysis::CentredPhase run = analysis::centred_phase(
      std::span<const double>(rates).subspan(s.begin, s.end - s.begin), tau0);
  a.uncertainty = adev_uncertainty(identify_adev_noise(run, analysis::Statistic::gradev, m), a.deviation, a.n_samples,
                                   a.request.confidence, true);
  a.timings.noise_s = seconds_since(t1);  // (centring the stretch included)
}

// rate_unit and phase_unit from the record's unit and the request's kind.
void assign_units(AllanAnalysis& a) {
  const bool angle = a.request.kind == InputKind::angle;
  const bool known = a.record.unit != model::RateUnitLabel{};
  const std::string u = model::suffix(a.record.unit);
  a.rate_unit = angle ? (known ? u + "/s" : "column unit/s") : a.record.unit_label();
  a.phase_unit = angle ? a.record.unit_label() : (known ? u + "·s" : "s × column unit");
}

// The unit the noise parameters are read in: the record's for a rate; for an
// angle its rate, the column's unit per second, which the table does not know.
model::RateUnitLabel noise_rate_unit(const AllanAnalysis& a) {
  if (a.request.kind == InputKind::angle) return {core::RateUnit::unknown, a.rate_unit};
  return a.record.unit;
}

}  // namespace

AllanAnalysis analyse_allan(const AllanRequest& request) {
  const analysis::TauSpec spec = analysis::parse_tau_spec(request.taus);  // RequestError "taus: ...", before reading
  const auto t_read = std::chrono::steady_clock::now();
  RateRecord record = std::move(read_rate_input(request.source, {request.source.column})[0]);
  const double read_s = seconds_since(t_read);
  AllanAnalysis a = analyse_allan(request, std::move(record));
  a.timings.read_s += read_s;
  return a;
}

AllanAnalysis analyse_allan(const AllanRequest& request, RateRecord record) {
  const analysis::TauSpec spec = analysis::parse_tau_spec(request.taus);
  AllanAnalysis a;
  a.request = request;
  a.record = std::move(record);
  const auto t_check = std::chrono::steady_clock::now();
  require_varying(a.record);
  a.timings.read_s = seconds_since(t_check);
  analyse_record(a, spec);
  return a;
}

void analyse_record(AllanAnalysis& a, const analysis::TauSpec& spec) {
  const AllanRequest& request = a.request;
  const analysis::Statistic stat = request.stat;
  const auto t_compute = std::chrono::steady_clock::now();
  const bool angle = request.kind == InputKind::angle;
  assign_units(a);
  if (analysis::count_missing(a.record.y) > 0) {
    analyse_gapped(a, spec);
    a.record.y = {};
    a.timings.compute_s = seconds_since(t_compute);
    return;
  }
  // mtie and tierms are of the phase itself: the angles as read, or τ0·Σy.
  std::vector<double> phase_points;
  if (analysis::is_time_interval_error(stat) && angle) phase_points = a.record.y;
  if (angle) {
    if (a.record.y.size() < 3)
      throw io::DataError(fmt::format("{}: an angle column needs at least 3 points", a.record.path));
    angle_to_rate(a.record.y, a.record.tau0_s);
    require_varying(a.record);  // a straight angle ramp is a constant rate
  }
  a.n_samples = a.record.y.size();
  std::vector<std::size_t> m;
  try {
    m = analysis::averaging_factors(spec, stat, a.n_samples, a.record.tau0_s);
  } catch (const io::DataError& e) {
    throw io::DataError(fmt::format("{}: {}", a.record.path, e.what()));
  }
  a.rounded_taus = analysis::off_grid_taus(spec, stat, a.record.tau0_s);
  if (!(request.confidence > 0 && request.confidence < 1)) throw RequestError("the confidence must be in (0, 1)");
  auto t_step = std::chrono::steady_clock::now();
  const auto lap = [&t_step] {
    const double s = seconds_since(t_step);
    t_step = std::chrono::steady_clock::now();
    return s;
  };
  // Centring takes the record's storage (the Allan sums reuse it).
  const analysis::CentredPhase phase = analysis::centred_phase(std::move(a.record.y), a.record.tau0_s);
  a.record.y = {};
  a.mean = phase.mean;
  a.timings.centre_s = lap();
  if (analysis::is_time_interval_error(stat)) {
    if (!angle) phase_points = analysis::phase_of(phase);
    a.deviation = analysis::time_interval_error(stat, phase_points, a.record.tau0_s, m);
    phase_points = {};
  } else {
    a.deviation = analysis::deviation(stat, phase, m);
  }
  a.timings.deviation_s = lap();
  // Noise type per τ from block means of the same sums (no copy of the record).
  std::vector<analysis::NoiseEstimate> noise = identify_adev_noise(phase, stat, m);
  a.timings.noise_s = lap();
  a.uncertainty = adev_uncertainty(std::move(noise), a.deviation, a.n_samples, request.confidence);
  a.timings.intervals_s = lap();
  a.timings.compute_s = seconds_since(t_compute);
}

std::string allan_json(const AllanAnalysis& a) {
  const analysis::DeviationResult& r = a.deviation;
  const std::string unit = deviation_unit(a, a.request.stat);
  const std::string sname(analysis::name(a.request.stat));
  nlohmann::json j = provenance_json(a.record, a.n_samples);
  j["stat"] = sname;
  j["kind"] = name(a.request.kind);
  j["statistic"] = long_name(a.request.stat);
  j["mean"] = a.mean;
  j["taus"] = a.request.taus;
  j["tau_s"] = r.tau_s;
  j["m"] = r.m;
  j["n_terms"] = r.n_terms;
  j["deviation"] = r.deviation;
  j[sname] = r.deviation;
  j["adev"] = r.deviation;  // contract key (docs/cli-contract.md): the chosen statistic's σ(τ)
  j["units"] = {{"tau_s", "s"}, {"deviation", unit}, {"mean", a.rate_unit},
                {"ci_low", unit}, {"ci_high", unit}};
  add_uncertainty_json(j, a.uncertainty, noise_rate_unit(a));
  for (const auto& t : a.rounded_taus) j["rounded_taus"].push_back({{"asked_s", t.asked_s}, {"used_s", t.used_s}});
  if (a.gaps.missing > 0)
    j["missing"] = {{"count", a.gaps.missing},
                    {"empty_or_nan_cells", a.gaps.missing_cells},
                    {"filled_for_time_gaps", a.gaps.filled_samples},
                    {"first_line", a.gaps.first_line},
                    {"noise_id_samples", {a.gaps.stretch_begin, a.gaps.stretch_end}},
                    {"noise_id_stride", a.gaps.stretch_stride},
                    {"note", "gradev over the terms whose samples are all present; alpha from the longest stretch "
                             "without a gap (noise_id_samples: [begin, end) rate samples; with noise_id_stride "
                             "k > 1, of angles k apart); no edf: null"}};
  return io::json_text(j) + "\n";
}

namespace {

// A figure of the table, or "-" where none is known (no edf for this
// statistic or a gapped record: NaN in the analysis, null in JSON).
std::string known_or_dash(double v, const char* spec) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string("-");
}

}  // namespace

std::string allan_text(const AllanAnalysis& a) {
  const analysis::DeviationResult& r = a.deviation;
  const AdevUncertainty& unc = a.uncertainty;
  const std::string unit = deviation_unit(a, a.request.stat);
  const std::string sname(analysis::name(a.request.stat));
  std::string out = fmt::format("{} ({}) of {} column '{}' in {}\n", long_name(a.request.stat), sname,
                                name(a.request.kind), a.request.source.column, a.record.path);
  out += fmt::format("{} rate samples{}, tau0 = {:.6g} s (from {}), mean rate = {:.9g} {}\n", a.n_samples,
                     a.request.kind == InputKind::angle ? fmt::format(" from {} angles", a.n_samples + 1) : "",
                     a.record.tau0_s, a.record.tau0_source, a.mean, a.rate_unit);
  if (a.gaps.missing > 0)
    out += fmt::format("missing: {} {} ({} empty or NaN cells, {} filled in for time gaps; first on line {}): gradev "
                       "over the terms whose {} are present, n_terms counts them\n",
                       a.gaps.missing, a.request.kind == InputKind::angle ? "angles" : "samples", a.gaps.missing_cells,
                       a.gaps.filled_samples, a.gaps.first_line,
                       a.request.kind == InputKind::angle ? "three angles" : "2m samples");
  out += fmt::format("{:>14}  {:>10}  {:>12}  {:>14}  {:>5}  {:>10}  {:>12}  {:>12}\n", "tau_s", "m", "n_terms",
                     sname + (unit.empty() ? "" : "_" + unit), "alpha", "edf", "ci_low", "ci_high");
  bool borrowed = false;  // an α taken from a shorter τ's factor (method neighbour), marked *
  for (std::size_t i = 0; i < r.m.size(); ++i) {
    const bool neighbour = unc.noise[i].method == analysis::NoiseMethod::neighbour;
    borrowed = borrowed || neighbour;
    out += fmt::format("{:>14.6g}  {:>10}  {:>12}  {:>14.6e}  {:>5}  {:>10}  {:>12}  {:>12}\n", r.tau_s[i], r.m[i],
                       r.n_terms[i], r.deviation[i], std::to_string(unc.noise[i].alpha) + (neighbour ? "*" : ""),
                       known_or_dash(unc.ci.edf[i], "{:.4g}"), known_or_dash(unc.ci.ci_low[i], "{:.5e}"),
                       known_or_dash(unc.ci.ci_high[i], "{:.5e}"));
  }
  const analysis::Statistic st = a.request.stat;
  const bool own_edf = st == analysis::Statistic::totdev || st == analysis::Statistic::mtotdev ||
                       st == analysis::Statistic::ttotdev || st == analysis::Statistic::htotdev ||
                       st == analysis::Statistic::theo1;
  out += fmt::format("alpha: noise type S_y ~ f^alpha (lag-1 ACF, R(n) for white vs flicker PM; B1/R(n) under "
                     "30 averages{}); ci: {:g} confidence ({})\n",
                     borrowed ? "; *: under 8 averages, not identified: the alpha of the largest power-of-two m "
                                "with at least 8"
                              : "",
                     unc.ci.confidence,
                     a.gaps.missing > 0
                         ? fmt::format("no edf for a gapped record, Greenhall & Riley's is a gap-free one's: -; alpha "
                                       "from the longest gap-free stretch, {}",
                                       a.gaps.stretch_stride > 1
                                           ? fmt::format("angles {}..{} every {} (no two consecutive rates present)",
                                                         a.gaps.stretch_begin, a.gaps.stretch_end - 1,
                                                         a.gaps.stretch_stride)
                                           : fmt::format("rate samples {}..{}", a.gaps.stretch_begin,
                                                         a.gaps.stretch_end - 1))
                     : own_edf ? std::string("edf of the total family and Theo1, NIST SP 1065 5.2.11-15; see "
                                             "analysis/total_edf.hpp")
                     : analysis::variance_kind(st).d == 0 ? fmt::format("no edf for {}: -", sname)
                                                          : std::string("edf by Greenhall & Riley 2003"));
  if (st == analysis::Statistic::theo1) out += "theo1: tau = 0.75 m tau0 (m even, >= 10)\n";
  for (const auto& note : allan_notes(a)) out += fmt::format("note: {}\n", note);
  out += noise_parameter_text(unc, noise_rate_unit(a));
  return out;
}

std::vector<std::string> allan_notes(const AllanAnalysis& a) {
  std::vector<std::string> notes;
  for (const auto& t : a.rounded_taus)
    notes.push_back(fmt::format("tau {:g} s is off the sample grid: rounded to the nearest m, tau {:g} s", t.asked_s,
                                t.used_s));
  return notes;
}

std::vector<AllanAnalysis> analyse_allan_columns(const AllanRequest& request, const std::vector<std::string>& columns) {
  if (columns.size() == 1) {
    AllanRequest one = request;
    one.source.column = columns.front();
    return {analyse_allan(one)};
  }
  const analysis::TauSpec spec = analysis::parse_tau_spec(request.taus);  // RequestError "taus: ..."
  const auto t_read = std::chrono::steady_clock::now();
  std::vector<RateRecord> records = read_rate_input(request.source, columns);
  for (const RateRecord& r : records) require_varying(r);
  const double read_s = seconds_since(t_read);
  std::vector<AllanAnalysis> out(records.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    AllanAnalysis& a = out[k];
    a.request = request;
    a.request.source.column = columns[k];
    a.record = std::move(records[k]);
    a.timings.read_s = read_s;  // (one reading for all the columns)
    analyse_record(a, spec);
  }
  return out;
}

AllanOutput allan_output(const AllanRequest& request, bool json, bool timings) {
  const std::vector<AllanAnalysis> all =
      analyse_allan_columns(request, column_names(request.source.column, "--col"));
  AllanOutput o;
  if (request.stat == analysis::Statistic::hdev)
    o.messages.push_back("note: hdev is the non-overlapping Hadamard deviation (as in Stable32 and allantools); the "
                         "overlapping one, which hdev was before, is --stat ohdev");
  for (const AllanAnalysis& a : all) {
    const std::string who = all.size() > 1 ? a.request.source.column + ": " : "";
    if (&a == &all.front())
      for (const auto& note : a.record.notes) o.messages.push_back(fmt::format("note: {}", note));
    if (timings) o.messages.push_back(who + allan_timings_text(a.timings));
    if (json)
      for (const auto& note : allan_notes(a)) o.messages.push_back(fmt::format("{}note: {}", who, note));
  }
  if (all.size() == 1) {
    o.out = json ? allan_json(all.front()) : allan_text(all.front());
    return o;
  }
  // Several columns: a JSON array of the one-column documents, in order;
  // the tables one after the other.
  if (json) {
    o.out = "[\n";
    for (std::size_t k = 0; k < all.size(); ++k) {
      std::string doc = allan_json(all[k]);
      doc.pop_back();  // its newline
      o.out += doc + (k + 1 < all.size() ? ",\n" : "\n");
    }
    o.out += "]\n";
  } else {
    for (std::size_t k = 0; k < all.size(); ++k) o.out += (k ? "\n" : "") + allan_text(all[k]);
  }
  return o;
}

std::string allan_timings_text(const AllanTimings& t) {
  return fmt::format(
      "read {:.3f} s, compute {:.3f} s (wall; centring {:.3f}, deviations {:.3f}, noise id {:.3f}, edf + intervals + "
      "noise parameters {:.3f})",
      t.read_s, t.compute_s, t.centre_s, t.deviation_s, t.noise_s, t.intervals_s);
}

}  // namespace resotherm::workflow
