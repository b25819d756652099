#pragma once
// Internal to the analysis module: centred_phase_of_phase's S written where
// the caller wants it (totdev's padded array), or one S_k at a time (mdev's
// prefix sums, with no S stored).
#include <cstddef>
#include <span>

namespace resotherm::analysis::detail {

// S_k = (x_k − x_0)/τ0 − k·ȳ of phase data x[0..N], ȳ = (x_N − x_0)/(N·τ0).
struct PhaseSum {
  double x0, rate_hz, mean;
  PhaseSum(std::span<const double> x, double tau0_s)
      : x0(x[0]), rate_hz(1.0 / tau0_s), mean((x[x.size() - 1] - x0) * rate_hz / static_cast<double>(x.size() - 1)) {}
  // k exact as a double (callers pass an int offset on a block base: that vectorises).
  double operator()(double x_k, double k) const { return (x_k - x0) * rate_hz - k * mean; }
};

// out[k] = (x_k − x_0)/τ0 − k·ȳ, k = 0..N (x.size() = N + 1 ≥ 2, τ0 > 0);
// returns ȳ = (x_N − x_0)/(N·τ0).
double phase_sums(std::span<const double> x, double tau0_s, double* out);

}  // namespace resotherm::analysis::detail
