#pragma once
// The total family of rate samples y[0..N), τ0 apart (NIST SP 1065 §5.2.11–
// 5.2.14; Riley 2008), from the centred running sums S (centred_phase.hpp;
// phase x = τ0·S, N + 1 points x_0..x_N). τ = m·τ0, M = n_terms.
//
// totdev  SP 1065 eq. (25): the phase extended at both ends by inverted
//         reflection, x*_{−j} = 2x_0 − x_j and x*_{N+j} = 2x_N − x_{N−j}
//         (j = 1..N−1), then the overlapping second differences at every
//         interior point: σ² = Σ_{i=1}^{N−1} (x*_{i−m} − 2x*_i + x*_{i+m})² / (2τ²(N−1)).
// mtotdev SP 1065 eq. (27): for each of the M = N − 3m + 2 subsequences of
//         3m phase points, remove the frequency offset estimated from the
//         means of its first and last halves, extend it to 9m points by
//         uninverted even reflection, and average the 6m squared averaged
//         second differences z_j = (1/m)Σ_{k<m}(x#_{j+k} − 2x#_{j+k+m} + x#_{j+k+2m}):
//         σ² = Σ_n (Σ_j z_j²/(6m)) / (2τ²M).
// ttotdev SP 1065 §5.2.13: τ/√3 · mtotdev (the rate's unit × s).
// htotdev SP 1065 §5.2.14: the same on 3m-point subsequences of the rates
//         y (M = N − 3m + 1), σ² = Σ_n (Σ_j z_j²/(6m)) / (6M); at m = 1 the
//         overlapping Hadamard deviation, as Stable32 computes it.
//
// Cost per τ: totdev O(N) (one pass over S, its reflections formed where read);
// mtotdev, ttotdev and htotdev O(N·m): each subsequence is detrended and
// reflected anew (the subsequence's trend changes every reflected point, so
// no term carries over from one n to the next). The terms are taken for 256
// subsequences at a time, position by position (vectorised along n), over
// the threads. A grid whose direct sums would cost more (--taus all: O(N³)
// in all) takes mtotdev's, ttotdev's and htotdev's from lag products
// instead, O(N²) for the whole grid (they agree to ~1e-15). See
// docs/benchmarks.md for what that costs.
//
// These are the raw estimators. Stable32 divides TOTDEV by
// totdev_bias_factor(α, m, N) for flicker and random-walk FM, and HTOTDEV at
// m ≥ 2 by htotdev_bias_factor(α); mtotdev and ttotdev it prints raw (its
// v1.60 tables; v1.53's all-τ tables are 1.17040 times larger throughout).
#include <cstddef>
#include <span>

#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

// totdev, mtotdev, ttotdev or htotdev.
bool is_total(Statistic stat) noexcept;

// σ(τ) at the given factors (each within 1..max_averaging_factor, checked
// by the caller, deviation()); threads 0 = hardware concurrency.
DeviationResult total_deviation(Statistic stat, const CentredPhase& phase, std::span<const std::size_t> m,
                                unsigned threads = 0);

// The totvar bias (SP 1065 §5.2.11): Totvar/Avar = 1 − a·τ/T, a = 1/(3 ln 2)
// for flicker FM (α = −1), 0.75 for random-walk FM (α ≤ −2), 0 otherwise;
// returns √(1 − a·m/(N+1)) for N rate samples (Stable32's OCXO table at
// m = 256..1024, α = −1, −2, needs it; T = (N+1)·τ0 as in total_edf.hpp).
double totdev_bias_factor(int alpha, std::size_t m, std::size_t n_samples) noexcept;

// Stable32's bias correction of HTOTDEV: σ_unbiased = σ / htotdev_bias_factor(α)
// with factor √(1 + a), a = −0.005, −0.149, −0.229, −0.283, −0.321 for
// α = 0, −1, −2, −3, −4 (Htot/Hvar of Howe et al., SP 1065 §5.2.14; only
// α = 0 could be checked against a Stable32 table here).
// α > 0: 1 (no correction: none is published for phase noise). Not applied
// at m = 1, where htotdev is the overlapping HDEV (Stable32's tables).
double htotdev_bias_factor(int alpha) noexcept;

}  // namespace resotherm::analysis
