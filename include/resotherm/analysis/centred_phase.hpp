#pragma once
// A rate (fractional-frequency-type) record turned into centred phase, the
// form every statistic of the Allan family is computed from (NIST SP 1065
// eq. (5): x is the running sum of y·τ0).
//
// Exactness: a large mean would swamp the second differences of the running
// sum, so the mean is removed first (shift + Σ(y − shift)/N with a shift on
// the data's scale, long-double block totals), and the running sum is
// accumulated in long double block bases with short double sums within a
// block before being rounded to double. With the mean 100× the noise and
// 10^8 samples the stored sums then keep ~12 digits of every difference
// (see docs/benchmarks.md and the large-mean test).
//
// From 2^18 samples both passes (the mean's sum, then the running sum) are
// split into one part per hardware thread; every part's running sum starts
// from its long-double base, known from the first pass.
#include <cstddef>
#include <span>
#include <vector>

namespace resotherm::analysis {

struct CentredPhase {
  double tau0_s = 1.0;       // sample interval, s
  double mean = 0.0;         // ȳ, removed before summing (the rate's unit)
  // sums[k] = Σ_{i<k} (y_i − ȳ), k = 0..N: N + 1 entries, unit × samples
  // (phase / τ0). Every statistic here is invariant to the removed mean.
  std::vector<double> sums;
  std::size_t n_samples() const noexcept { return sums.empty() ? 0 : sums.size() - 1; }
};

// Copies y. Precondition: tau0_s > 0 (DataError otherwise).
CentredPhase centred_phase(std::span<const double> y, double tau0_s);
// Reuses y's storage (no second copy of a long record): y is consumed.
CentredPhase centred_phase(std::vector<double>&& y, double tau0_s);

// Phase data x[0..N] (N + 1 points, the rate's unit × s) already are that
// sum: S[k] = (x_k − x_0)/τ0 − k·ȳ with ȳ = (x_N − x_0)/(N·τ0) (SP 1065
// eq. (5) read backwards), in one pass without forming the rates (no
// rounding beyond the phase's own). `storage` is reused for S (no memset
// when it already has N + 1 entries). Preconditions: tau0_s > 0 and N ≥ 1
// (DataError otherwise).
CentredPhase centred_phase_of_phase(std::span<const double> x, double tau0_s, std::vector<double>&& storage = {});

}  // namespace resotherm::analysis
