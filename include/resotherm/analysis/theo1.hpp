#pragma once
// Thêo1 (D. A. Howe and T. N. Tasset, "Thêo1: characterization of very
// long-term frequency stability", Proc. 18th EFTF 2004; NIST SP 1065
// §5.2.15, eq. (29)) of rate samples y[0..N), from the centred running sums
// S (phase x = τ0·S, N + 1 points): for even m, 10 ≤ m ≤ N,
//   Thêo1²(m) = 1/(0.75·(N+1−m)·(m·τ0)²) · Σ_{i=0}^{N−m} Σ_{δ=0}^{m/2−1}
//               [(x_i − x_{i−δ+m/2}) + (x_{i+m} − x_{i+δ+m/2})]² / (m/2 − δ),
// at τ = 0.75·m·τ0, with (N + 1 − m)·m/2 terms (Stable32's '#').
// This is the raw estimator (Stable32's "Alpha = 0" tables); the bias
// correction Stable32 applies for a chosen α ≠ 0 is not implemented.
//
// Cost: O(N·m/2) per τ (every (i, δ) term), in blocks of i that keep the
// 2·m points one block reads in cache, over the threads. A grid whose
// direct sums would cost more (--taus all: O(N³) in all) takes them from
// the lag products of S instead, O(N·m_max + Σm) in all, in twice the
// working precision (the expanded squares cancel): the two agree to ~1e-15.
// docs/benchmarks.md has the timings.
#include <cstddef>
#include <span>

#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

// The averaging time of Thêo1 at factor m: 0.75·m·τ0, s.
inline double theo1_tau_s(std::size_t m, double tau0_s) noexcept { return 0.75 * static_cast<double>(m) * tau0_s; }

// σ at the given even factors (10 ≤ m ≤ N, checked by deviation()); threads 0 = as the work is worth.
DeviationResult theo1_deviation(const CentredPhase& phase, std::span<const std::size_t> m, unsigned threads = 0);

}  // namespace resotherm::analysis
