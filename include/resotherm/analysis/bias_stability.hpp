#pragma once
// Bias and bias stability of a rate record (GJB 2426A style): the mean of
// all samples, and the 1σ (n − 1) scatter of the means of consecutive,
// non-overlapping windows of τ seconds. τ = 10 s by default (docs/cli-contract.md).
#include <cstddef>
#include <span>

namespace resotherm::analysis {

struct BiasStabilityOptions {
  double tau_s = 10.0;  // window length, s; rounded to m = τ/τ0 samples (m ≥ 1)
};

struct BiasStability {
  double mean = 0.0;             // bias: mean of all samples, the rate's unit
  double stability = 0.0;        // SD (n − 1) of the window means, the rate's unit
  double tau_s = 0.0;            // window actually used, m·τ0, s
  std::size_t samples_per_window = 0;  // m
  std::size_t n_windows = 0;     // ⌊N/m⌋ (trailing samples beyond them unused)
  std::size_t n_samples = 0;     // N
};

// RequestError if τ ≤ 0; DataError if tau0_s ≤ 0, τ < τ0/2, or fewer than 2
// windows fit.
BiasStability bias_stability(std::span<const double> y, double tau0_s,
                             const BiasStabilityOptions& options = {});

}  // namespace resotherm::analysis
