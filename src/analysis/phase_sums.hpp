#pragma once
// Internal to the analysis module: centred_phase_of_phase's S written where
// the caller wants it (totdev's padded array).
#include <span>

namespace resotherm::analysis::detail {

// out[k] = (x_k − x_0)/τ0 − k·ȳ, k = 0..N (x.size() = N + 1 ≥ 2, τ0 > 0);
// returns ȳ = (x_N − x_0)/(N·τ0).
double phase_sums(std::span<const double> x, double tau0_s, double* out);

}  // namespace resotherm::analysis::detail
