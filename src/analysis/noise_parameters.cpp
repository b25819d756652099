#include "resotherm/analysis/noise_parameters.hpp"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

// One IEEE 952 term: nominal log-log slope p of σ and the constant a in
// σ²(τ) = a·X²·τ^(2p) for the parameter X.
struct Term {
  double slope;
  double variance_factor;
};
// Order: Q, N, B, K, R.
constexpr double floor2 = bias_instability_floor_factor * bias_instability_floor_factor;
constexpr std::array<Term, 5> terms{{{-1.0, 3.0}, {-0.5, 1.0}, {0.0, floor2}, {0.5, 1.0 / 3.0}, {1.0, 0.5}}};

// Least-squares slope of log σ on log τ over points [lo, hi].
double ls_slope(const std::vector<double>& lt, const std::vector<double>& ls, std::size_t lo, std::size_t hi) {
  double mt = 0, ms = 0;
  const auto n = static_cast<double>(hi - lo + 1);
  for (std::size_t i = lo; i <= hi; ++i) {
    mt += lt[i];
    ms += ls[i];
  }
  mt /= n;
  ms /= n;
  double stt = 0, sts = 0;
  for (std::size_t i = lo; i <= hi; ++i) {
    stt += (lt[i] - mt) * (lt[i] - mt);
    sts += (lt[i] - mt) * (ls[i] - ms);
  }
  return sts / stt;
}

ParameterReading& reading(NoiseParameters& p, std::size_t k) {
  switch (k) {
    case 0: return p.quantization_u_s;
    case 1: return p.angle_random_walk_u_rts;
    case 2: return p.bias_instability_u;
    case 3: return p.rate_random_walk_u_per_rts;
    default: return p.rate_ramp_u_per_s;
  }
}

// Combined weighted fit of σ² = Σ c_k τ^(2p_k) with c_k ≥ 0 over the
// active terms; returns c per term (0 for inactive or dropped).
std::array<double, 5> combined_fit(const std::vector<double>& tau, const std::vector<double>& sigma,
                                   std::array<bool, 5> active) {
  std::array<double, 5> c{};
  for (;;) {
    std::vector<std::size_t> cols;
    for (std::size_t k = 0; k < terms.size(); ++k)
      if (active[k]) cols.push_back(k);
    if (cols.empty()) return c;
    const auto rows = static_cast<Eigen::Index>(tau.size());
    Eigen::MatrixXd a(rows, static_cast<Eigen::Index>(cols.size()));
    Eigen::VectorXd b(rows);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      // Relative residual (÷σ²) with weight 1/τ: var(σ̂²)/σ⁴ ∝ τ (edf ∝ T/τ).
      const double w = 1 / (sigma[ui] * sigma[ui] * std::sqrt(tau[ui]));
      for (std::size_t j = 0; j < cols.size(); ++j)
        a(i, static_cast<Eigen::Index>(j)) = w * std::pow(tau[ui], 2 * terms[cols[j]].slope);
      b(i) = w * sigma[ui] * sigma[ui];
    }
    const Eigen::VectorXd scale = a.colwise().norm().transpose();
    for (Eigen::Index j = 0; j < a.cols(); ++j) a.col(j) /= scale(j);
    const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b).cwiseQuotient(scale);
    Eigen::Index worst = -1;
    for (Eigen::Index j = 0; j < x.size(); ++j)
      if (x(j) <= 0 && (worst < 0 || x(j) * scale(j) < x(worst) * scale(worst))) worst = j;
    if (worst < 0) {
      for (std::size_t j = 0; j < cols.size(); ++j) c[cols[j]] = x(static_cast<Eigen::Index>(j));
      return c;
    }
    active[cols[static_cast<std::size_t>(worst)]] = false;
  }
}

}  // namespace

NoiseParameters read_noise_parameters(const DeviationResult& allan, const NoiseParameterOptions& options) {
  const std::size_t n = allan.tau_s.size();
  if (n < 3 || allan.deviation.size() != n) throw DataError("read_noise_parameters: need >= 3 (tau, sigma) points");
  std::vector<double> lt(n), ls(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(allan.tau_s[i] > 0) || !(allan.deviation[i] > 0) || !std::isfinite(allan.tau_s[i]) ||
        !std::isfinite(allan.deviation[i]))
      throw DataError("read_noise_parameters: tau and sigma must be finite and > 0");
    if (i > 0 && !(allan.tau_s[i] > allan.tau_s[i - 1]))
      throw DataError("read_noise_parameters: tau must increase");
    lt[i] = std::log(allan.tau_s[i]);
    ls[i] = std::log(allan.deviation[i]);
  }
  std::vector<double> local(n);
  for (std::size_t i = 0; i < n; ++i) local[i] = ls_slope(lt, ls, i == 0 ? 0 : i - 1, i + 1 < n ? i + 1 : i);

  NoiseParameters out;
  std::array<bool, 5> active{};
  for (std::size_t k = 0; k < terms.size(); ++k) {
    // Longest run of points within tolerance of this term's slope.
    std::size_t best_lo = 0, best_len = 0;
    for (std::size_t i = 0; i < n;) {
      if (!(std::abs(local[i] - terms[k].slope) <= options.slope_tolerance)) {  // NaN: not a run either
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < n && std::abs(local[j] - terms[k].slope) <= options.slope_tolerance) ++j;
      if (j - i > best_len) {
        best_lo = i;
        best_len = j - i;
      }
      i = j;
    }
    if (best_len < std::max<std::size_t>(options.min_points, 1)) continue;
    ParameterReading& r = reading(out, k);
    r.found = true;
    r.points = best_len;
    r.tau_min_s = allan.tau_s[best_lo];
    r.tau_max_s = allan.tau_s[best_lo + best_len - 1];
    if (k == 2) {  // flat: the minimum σ in the region
      double lowest = allan.deviation[best_lo];
      for (std::size_t i = best_lo; i < best_lo + best_len; ++i) lowest = std::min(lowest, allan.deviation[i]);
      r.line_value = lowest / bias_instability_floor_factor;
    } else {  // fixed-slope line: log C = mean(log σ − p·log τ); σ² = a·X²·τ^(2p)
      double log_c = 0;
      for (std::size_t i = best_lo; i < best_lo + best_len; ++i) log_c += ls[i] - terms[k].slope * lt[i];
      log_c /= static_cast<double>(best_len);
      r.line_value = std::exp(log_c) / std::sqrt(terms[k].variance_factor);
    }
    active[k] = true;
  }

  const std::array<double, 5> c = combined_fit(allan.tau_s, allan.deviation, active);
  for (std::size_t k = 0; k < terms.size(); ++k) {
    ParameterReading& r = reading(out, k);
    if (!r.found) continue;
    r.value = c[k] > 0 ? std::sqrt(c[k] / terms[k].variance_factor) : r.line_value;
  }
  return out;
}

DegPerHourNoiseParameters in_deg_per_hour(const NoiseParameters& p) {
  const auto scaled = [&p](NoiseTerm t) {
    ParameterReading r = reading(p, t);
    r.value *= deg_per_hour_factor(t);
    r.line_value *= deg_per_hour_factor(t);
    return r;
  };
  DegPerHourNoiseParameters d;
  d.quantization_deg = scaled(NoiseTerm::quantization);
  d.angle_random_walk_deg_per_rth = scaled(NoiseTerm::angle_random_walk);
  d.bias_instability_deg_per_h = scaled(NoiseTerm::bias_instability);
  d.rate_random_walk_deg_per_h_per_rth = scaled(NoiseTerm::rate_random_walk);
  d.rate_ramp_deg_per_h2 = scaled(NoiseTerm::rate_ramp);
  return d;
}

const ParameterReading& reading(const NoiseParameters& p, NoiseTerm t) noexcept {
  switch (t) {
    case NoiseTerm::quantization: return p.quantization_u_s;
    case NoiseTerm::angle_random_walk: return p.angle_random_walk_u_rts;
    case NoiseTerm::bias_instability: return p.bias_instability_u;
    case NoiseTerm::rate_random_walk: return p.rate_random_walk_u_per_rts;
    case NoiseTerm::rate_ramp: break;
  }
  return p.rate_ramp_u_per_s;
}

double slope_line_deviation(NoiseTerm t, double value, double tau_s) noexcept {
  switch (t) {
    case NoiseTerm::quantization: return std::sqrt(3.0) * value / tau_s;
    case NoiseTerm::angle_random_walk: return value / std::sqrt(tau_s);
    case NoiseTerm::bias_instability: return bias_instability_floor_factor * value;
    case NoiseTerm::rate_random_walk: return value * std::sqrt(tau_s / 3.0);
    case NoiseTerm::rate_ramp: break;
  }
  return value * tau_s / std::sqrt(2.0);
}

double reading_tau_s(NoiseTerm t) noexcept {
  return t == NoiseTerm::angle_random_walk ? 1.0 : t == NoiseTerm::rate_random_walk ? 3.0 : 0.0;
}

// (°/h)·s = °/3600; √s = √h/60; per √s = 60 per √h; per s = 3600 per h.
double deg_per_hour_factor(NoiseTerm t) noexcept {
  switch (t) {
    case NoiseTerm::quantization: return 1.0 / 3600;
    case NoiseTerm::angle_random_walk: return 1.0 / 60;
    case NoiseTerm::bias_instability: return 1.0;
    case NoiseTerm::rate_random_walk: return 60;
    case NoiseTerm::rate_ramp: break;
  }
  return 3600;
}

std::string_view deg_per_hour_unit(NoiseTerm t) noexcept {
  switch (t) {
    case NoiseTerm::quantization: return "°";
    case NoiseTerm::angle_random_walk: return "°/√h";
    case NoiseTerm::bias_instability: return "°/h";
    case NoiseTerm::rate_random_walk: return "°/h/√h";
    case NoiseTerm::rate_ramp: break;
  }
  return "°/h²";
}

const char* deg_per_hour_ascii_unit(NoiseTerm t) noexcept {
  switch (t) {
    case NoiseTerm::quantization: return "deg";
    case NoiseTerm::angle_random_walk: return "deg/sqrt(h)";
    case NoiseTerm::bias_instability: return "deg/h";
    case NoiseTerm::rate_random_walk: return "deg/h/sqrt(h)";
    case NoiseTerm::rate_ramp: break;
  }
  return "deg/h^2";
}

}  // namespace resotherm::analysis
