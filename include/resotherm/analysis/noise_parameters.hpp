#pragma once
// Gyro noise parameters from an overlapping Allan deviation curve, IEEE Std
// 952-1997 Annex C (C.1 the terms, C.2 reading them): each noise term shows
// as a straight line of known slope in log σ vs log τ,
//   quantization      Q  σ = √3·Q/τ          slope −1
//   angle random walk N  σ = N/√τ            slope −½  (read at τ = 1)
//   bias instability  B  σ_floor = 0.664·B   slope  0  (the flat minimum;
//                                                       0.664 = sqrt(2 ln2/π))
//   rate random walk  K  σ = K·sqrt(τ/3)     slope +½  (read at τ = 3)
//   rate ramp         R  σ = R·τ/√2          slope +1
// with τ in seconds, so, for a rate in a unit u: Q in u·s (an angle),
// N in u·√s, B in u, K in u/√s, R in u/s.
//
// Reading ("slope line", as the standard draws it): the local slope at a
// point is the least-squares slope of log σ on log τ over it and its two
// neighbours (two points at the ends). A point belongs to the region of a
// term when |local slope − nominal| ≤ slope_tolerance (0.2 by default,
// below half the 0.5 spacing of the nominal slopes, so a point belongs to
// one region at most; 0.15 lost the +½ region of noisy long-τ ends in
// simulation). The longest contiguous run of such points (≥
// min_points) is the term's τ range; a line of the fixed nominal slope is
// fitted there by least squares in log-log (its intercept is the mean of
// log σ − slope·log τ) and the parameter read from it. B is the smallest σ
// in the flat region divided by 0.664.
//
// Terms that overlap bias slope-line readings (in a flat region of width
// w decades bounded by −½ and +½ terms, the minimum exceeds the flicker
// floor by a factor ≈ sqrt(1 + 2·10^(−w/2))). The combined fit removes this:
// the variances add (Annex C.1), so σ²(τ) = Σ c_k·τ^(2p_k) over the terms
// that showed is fitted by weighted linear least squares over all points
// (residuals relative to σ_i², weighted by 1/τ_i since the relative variance
// of σ̂² grows as τ/T, edf ∝ T/τ) with every c_k ≥ 0
// (a term whose coefficient would be negative is dropped and the fit
// repeated). The combined value is the parameter; the slope-line value and
// its τ range say where the term shows.
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/noise_model_fit.hpp"

#include <cstddef>
#include <string_view>

namespace resotherm::analysis {

struct NoiseParameterOptions {
  double slope_tolerance = 0.2;   // |local slope − nominal| for a point to count in a term's region
  std::size_t min_points = 2;     // points a region needs before its term is read
};

struct ParameterReading {
  bool found = false;        // the term showed (a region of its slope with ≥ min_points)
  double value = 0;          // combined fit (see above); the unit is in the field name
  double line_value = 0;     // IEEE 952 slope-line reading over [tau_min_s, tau_max_s]
  double tau_min_s = 0;      // τ range of the region, s
  double tau_max_s = 0;
  std::size_t points = 0;    // curve points in the region
};

// In the rate's unit u with seconds (u = the unit of the deviation).
struct NoiseParameters {
  ParameterReading quantization_u_s;         // Q, u·s
  ParameterReading angle_random_walk_u_rts;  // N, u·√s (= σ at τ = 1 s on the −½ line)
  ParameterReading bias_instability_u;       // B, u
  ParameterReading rate_random_walk_u_per_rts;  // K, u/√s (= σ at τ = 3 s on the +½ line)
  ParameterReading rate_ramp_u_per_s;        // R, u/s
};

// Reads the parameters from an Allan deviation curve (oadev recommended;
// any statistic is accepted, the formulas are those of the Allan variance).
// Throws DataError for fewer than 3 points or σ ≤ 0, τ ≤ 0.
NoiseParameters read_noise_parameters(const DeviationResult& allan, const NoiseParameterOptions& options = {});

// The same parameters for a rate in °/h, in the customary gyro units:
//   Q [°]       = Q[(°/h)·s] / 3600       ((°/h)·s = °/3600)
//   N [°/√h]    = N[(°/h)·√s] / 60        (√s = √h/60)
//   B [°/h]     = B[°/h]
//   K [°/h/√h]  = K[(°/h)/√s] · 60
//   R [°/h²]    = R[(°/h)/s] · 3600
// E.g. σ(1 s) = 3 °/h on the −½ line is N = 3/60 = 0.05 °/√h.
// τ ranges stay in seconds.
struct DegPerHourNoiseParameters {
  ParameterReading quantization_deg;
  ParameterReading angle_random_walk_deg_per_rth;
  ParameterReading bias_instability_deg_per_h;
  ParameterReading rate_random_walk_deg_per_h_per_rth;
  ParameterReading rate_ramp_deg_per_h2;
};
DegPerHourNoiseParameters in_deg_per_hour(const NoiseParameters& p_u_deg_per_h);

// The flicker floor σ_floor = bias_instability_floor_factor·B (Annex C.1):
// sqrt(2 ln2/π) = 0.6643 as the standard rounds it.
inline constexpr double bias_instability_floor_factor = 0.664;

// The reading of one term.
const ParameterReading& reading(const NoiseParameters& p, NoiseTerm t) noexcept;
// σ(τ) on the slope line of term t for its parameter `value` (the table at
// the top: Q √3·Q/τ, N N/√τ, B 0.664·B, K K·√(τ/3), R R·τ/√2).
double slope_line_deviation(NoiseTerm t, double value, double tau_s) noexcept;
// The τ at which the standard reads a term off its line: N at 1 s, K at
// 3 s; 0 for Q, B and R (read over their region).
double reading_tau_s(NoiseTerm t) noexcept;
// in_deg_per_hour's factor for term t (1/3600, 1/60, 1, 60, 3600) and the
// customary unit it gives ("°", "°/√h", "°/h", "°/h/√h", "°/h²").
double deg_per_hour_factor(NoiseTerm t) noexcept;
std::string_view deg_per_hour_unit(NoiseTerm t) noexcept;
// The same unit in ASCII ("deg", "deg/sqrt(h)", "deg/h", "deg/h/sqrt(h)",
// "deg/h^2"), for outputs read by programs (noise's text and JSON).
const char* deg_per_hour_ascii_unit(NoiseTerm t) noexcept;

}  // namespace resotherm::analysis
