// The analysis layer for Python: the Allan family at given averaging factors
// (what resotherm.allantools is built on), the whole `adev` analysis of an
// array (deviation, noise type, edf, intervals, IEEE 952 parameters), bias
// the IEEE 952 readings of a curve. Arrays are read in place (arrays.hpp); the GIL is released
// while the library computes.
#include <pybind11/stl.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/gap_resistant_deviation.hpp"
#include "resotherm/analysis/noise_identification.hpp"
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/analysis/tau_grid.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/workflow/allan_analysis.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::python {

using analysis::Statistic;

namespace {

Statistic statistic_named(const std::string& text) {
  if (const analysis::StatisticInfo* s = analysis::statistic_named(text)) return s->statistic;
  throw py::value_error(fmt::format("stat must be one of {}, not '{}'", analysis::statistic_names(", "), text));
}

// The input: rate data y are summed by the library (analysis::centred_phase,
// read in place); phase data x already are that sum
// (analysis::centred_phase_of_phase, or analysis::phase_deviation straight
// from x).
struct Samples {
  std::span<const double> rate;  // data_type rate: the input, in place
  std::span<const double> x;     // data_type phase: the input, in place
  bool phase = false;
  std::string label;  // for the error message
  std::size_t n_rates() const { return phase ? x.size() - 1 : rate.size(); }
};

bool is_phase(const std::string& data_type) {
  if (data_type == "phase") return true;
  if (data_type == "rate" || data_type == "freq") return false;
  throw py::value_error(fmt::format("data_type must be 'rate', 'freq' or 'phase', not '{}'", data_type));
}

// Bit 63 set if v is inf or NaN (an exponent of all ones carries into it):
// OR-ed over a record without a branch, so the loop vectorises.
constexpr std::uint64_t non_finite_bit(double v) {
  return (std::bit_cast<std::uint64_t>(v) & 0x7ff0000000000000u) + (std::uint64_t{1} << 52);
}

void require_finite(std::span<const double> x, const std::string& label) {
  std::uint64_t any = 0;
  for (double v : x) any |= non_finite_bit(v);
  if (!(any >> 63)) return;  // the sample is looked for only when one is bad
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw io::DataError(fmt::format("{}: sample {} is {}: the Allan family needs finite samples", label, i,
                                      io::format_number(x[i])));
}

// check_phase false: phase data left unchecked (the caller checks the results).
Samples samples(const InArray& data, double rate_hz, bool phase, const std::string& label,
                bool check_phase = true) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw py::value_error("rate_hz must be a finite number > 0");
  Samples s;
  s.phase = phase;
  s.label = label;
  const std::span<const double> v = view(data, "data");
  if (!phase || check_phase) require_finite(v, label);
  if (!phase) {
    s.rate = v;
    return s;
  }
  if (v.size() < 2) throw io::DataError(fmt::format("{}: phase data needs at least 2 points", label));
  s.x = v;
  return s;
}

// The running sums' storage, kept from one call to the next (per thread): a
// fresh vector of N + 1 doubles costs a memset and page faults, at 10^6
// samples as much as a statistic's pass over the sums. Give it back with
// recycle() when done. (It keeps the largest record seen, per thread.)
std::vector<double>& sums_buffer() {
  static thread_local std::vector<double> buffer;
  return buffer;
}

void recycle(analysis::CentredPhase&& p) { sums_buffer() = std::move(p.sums); }

analysis::CentredPhase centre(const Samples& s, double tau0_s) {
  std::vector<double> storage = std::move(sums_buffer());
  if (s.phase) return analysis::centred_phase_of_phase(s.x, tau0_s, std::move(storage));
  storage.reserve(s.rate.size() + 1);
  storage.assign(s.rate.begin(), s.rate.end());
  return analysis::centred_phase(std::move(storage), tau0_s);
}

// Statistics whose every τ uses every phase point (allan_deviation.hpp), and
// adev and hdev when m = 1 is asked for (their terms then overlap): a NaN or
// infinity shows in a σ, so phase data need no check beforehand.
bool uses_every_point(Statistic stat, const std::vector<std::size_t>& m) {
  if (stat == Statistic::adev || stat == Statistic::hdev) return std::find(m.begin(), m.end(), 1) != m.end();
  return stat == Statistic::oadev || stat == Statistic::ohdev || stat == Statistic::mdev || stat == Statistic::tdev ||
         stat == Statistic::gradev;
}

std::vector<std::size_t> averaging_factors(const std::vector<std::int64_t>& m_in) {
  std::vector<std::size_t> m;
  for (std::int64_t v : m_in) {
    if (v < 1) throw py::value_error(fmt::format("averaging factors must be ≥ 1, got {}", v));
    m.push_back(static_cast<std::size_t>(v));
  }
  return m;
}

analysis::Reach parse_reach(const std::string& text) {
  if (text == "standard") return analysis::Reach::standard;
  if (text == "extended") return analysis::Reach::extended;
  throw py::value_error(fmt::format("reach must be 'standard' or 'extended', not '{}'", text));
}

py::tuple result_tuple(const analysis::DeviationResult& r) {
  return py::make_tuple(to_numpy(r.tau_s), to_numpy(r.deviation), to_numpy_i64(r.n_terms));
}

// σ at the given averaging factors: (tau_s, deviation, n_terms).
py::tuple allan_at(const std::string& stat_name, const InArray& data, double rate_hz,
                   const std::vector<std::int64_t>& m_in, const std::string& data_type, unsigned threads,
                   const std::string& reach) {
  const Statistic stat = statistic_named(stat_name);
  const bool phase_data = is_phase(data_type);
  const std::vector<std::size_t> m = averaging_factors(m_in);
  Samples s = samples(data, rate_hz, phase_data, "data", !uses_every_point(stat, m));
  const analysis::DeviationOptions options{.threads = threads, .reach = parse_reach(reach)};
  analysis::DeviationResult r;
  {
    py::gil_scoped_release release;
    if (phase_data) {
      r = analysis::phase_deviation(stat, s.x, 1.0 / rate_hz, m, options);
    } else {
      analysis::CentredPhase phase = centre(s, 1.0 / rate_hz);
      r = analysis::deviation(stat, phase, m, options);
      recycle(std::move(phase));
    }
  }
  // Unchecked phase data: a σ that is not finite comes from a bad sample
  // (named here) or from overflow (returned as computed).
  if (phase_data && !std::all_of(r.deviation.begin(), r.deviation.end(), [](double v) { return std::isfinite(v); }))
    require_finite(s.x, s.label);
  return result_tuple(r);
}

// NaN is a missing sample where gaps are allowed; an infinity never is.
void refuse_infinities(std::span<const double> v, const std::string& label) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isinf(v[i]))
      throw io::DataError(fmt::format("{}: sample {} is {}: gradev reads NaN as missing, an infinity is an error",
                                      label, i, io::format_number(v[i])));
}

// gradev of a record with NaN as missing values (gap_resistant_deviation.hpp).
py::tuple gradev_at(const InArray& data, double rate_hz, const std::vector<std::int64_t>& m_in,
                    const std::string& data_type, unsigned threads) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw py::value_error("rate_hz must be a finite number > 0");
  const bool phase = is_phase(data_type);
  const std::span<const double> v = view(data, "data");
  refuse_infinities(v, "data");
  const std::vector<std::size_t> m = averaging_factors(m_in);
  analysis::DeviationResult r;
  {
    py::gil_scoped_release release;
    r = analysis::gap_resistant_deviation(phase ? analysis::GapInput::phase : analysis::GapInput::rate, v,
                                          1.0 / rate_hz, m, threads);
  }
  return result_tuple(r);
}

py::dict reading_dict(const analysis::ParameterReading& r) {
  py::dict d;
  d["found"] = r.found;
  d["value"] = r.value;
  d["slope_line_value"] = r.line_value;  // the key `resotherm adev --json` writes
  d["tau_min_s"] = r.tau_min_s;
  d["tau_max_s"] = r.tau_max_s;
  d["points"] = r.points;
  return d;
}

// IEEE 952 readings under their unit-carrying names (u = the rate's unit).
py::dict parameters_of(const analysis::NoiseParameters& p, core::RateUnit unit) {
  py::dict d;
  d["quantization_u_s"] = reading_dict(p.quantization_u_s);
  d["angle_random_walk_u_rts"] = reading_dict(p.angle_random_walk_u_rts);
  d["bias_instability_u"] = reading_dict(p.bias_instability_u);
  d["rate_random_walk_u_per_rts"] = reading_dict(p.rate_random_walk_u_per_rts);
  d["rate_ramp_u_per_s"] = reading_dict(p.rate_ramp_u_per_s);
  if (unit == core::RateUnit::deg_per_h) {
    const auto g = analysis::in_deg_per_hour(p);
    d["quantization_deg"] = reading_dict(g.quantization_deg);
    d["angle_random_walk_deg_per_rth"] = reading_dict(g.angle_random_walk_deg_per_rth);
    d["bias_instability_deg_per_h"] = reading_dict(g.bias_instability_deg_per_h);
    d["rate_random_walk_deg_per_h_per_rth"] = reading_dict(g.rate_random_walk_deg_per_h_per_rth);
    d["rate_ramp_deg_per_h2"] = reading_dict(g.rate_ramp_deg_per_h2);
  }
  return d;
}

py::dict noise_parameters(const InArray& tau_s, const InArray& sigma, const std::string& unit, double slope_tolerance,
                          std::size_t min_points) {
  const auto t = view(tau_s, "tau_s");
  const auto s = view(sigma, "deviation");
  if (t.size() != s.size()) throw py::value_error("tau_s and deviation must have the same length");
  analysis::DeviationResult r;
  r.tau_s.assign(t.begin(), t.end());
  r.deviation.assign(s.begin(), s.end());
  r.m.resize(t.size(), 1);
  r.n_terms.resize(t.size(), 1);
  const analysis::NoiseParameters p =
      analysis::read_noise_parameters(r, {.slope_tolerance = slope_tolerance, .min_points = min_points});
  return parameters_of(p, core::rate_unit_from_name(unit));
}

}  // namespace

Statistic parse_statistic(const std::string& text) { return statistic_named(text); }

py::dict noise_parameters_dict(const analysis::NoiseParameters& p, core::RateUnit unit) {
  return parameters_of(p, unit);
}

void add_analysis(py::module_& m) {
  m.def(
      "statistics",
      [] {
        py::list out;
        for (const analysis::StatisticInfo& row : analysis::all_statistics) {
          const Statistic s = row.statistic;
          const auto k = analysis::variance_kind(s);
          py::dict d;
          d["name"] = std::string(row.name);
          d["long_name"] = std::string(row.long_name);
          d["citation"] = std::string(row.citation);
          d["d"] = k.d;
          d["overlapping"] = k.overlapping;
          d["modified"] = k.modified;
          out.append(d);
        }
        return out;
      },
      "The library's statistics (analysis::all_statistics): name, long name, citation and GR variance kind (d, overlapping, modified).");
  m.def("n_terms",
        [](const std::string& stat, std::size_t n_samples, std::size_t m) {
          return analysis::n_terms(statistic_named(stat), n_samples, m);
        },
        py::arg("stat"), py::arg("n_samples"), py::arg("m"));
  m.def("allan_at", &allan_at, py::arg("stat"), py::arg("data"), py::arg("rate_hz"), py::arg("m"),
        py::arg("data_type") = "rate", py::arg("threads") = 0u, py::arg("reach") = "standard",
        "σ(τ) of `stat` at averaging factors m: (tau_s, deviation, n_terms). data_type 'rate' (or 'freq') or "
        "'phase' (then rates are (x[i+1] − x[i])·rate_hz). reach 'extended': totdev to m = N, theo1 from m = 2 "
        "(allantools' ranges; analysis::Reach).");
  m.def("gradev_at", &gradev_at, py::arg("data"), py::arg("rate_hz"), py::arg("m"), py::arg("data_type") = "rate",
        py::arg("threads") = 0u,
        "gradev with NaN as missing: (tau_s, deviation, n_terms), n_terms the terms whose inputs are present "
        "(phase: the three points; rate: the 2m samples spanned).");
  m.def("chi2_quantile", &analysis::chi2_quantile, py::arg("p"), py::arg("dof"),
        "Quantile of chi-squared(dof) at probability p (Boost.Math).");
  m.def(
      "simple_edf",
      [](std::optional<int> alpha, std::size_t m, std::size_t n_phase, const std::string& range) {
        if (range != "sp1065" && range != "allantools")
          throw py::value_error(fmt::format("range must be 'sp1065' or 'allantools', not '{}'", range));
        const auto r = range == "allantools" ? analysis::EdfRange::allantools : analysis::EdfRange::sp1065;
        // (None: a noise type outside Table 5)
        return analysis::simple_edf(alpha.value_or(std::numeric_limits<int>::min()), m, n_phase, r);
      },
      py::arg("alpha"), py::arg("m"), py::arg("n_phase"), py::arg("range") = "sp1065",
      "NIST SP 1065 Table 5 edf (analysis::simple_edf); range 'allantools': any m, N − 1 outside the table.");
  m.def("noise_parameters", &noise_parameters, py::arg("tau_s"), py::arg("deviation"), py::arg("unit"),
        py::arg("slope_tolerance"), py::arg("min_points"));
  m.def("_last_input_address", [] { return last_input_address(); },
        "Address of the last input buffer read (tests: float64 contiguous input is not copied).");
}

}  // namespace resotherm::python
