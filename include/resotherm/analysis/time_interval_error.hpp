#pragma once
// Time interval error statistics of a phase record x[0..N] (N + 1 points,
// τ0 apart; for a rate record x = τ0·Σy, the rate's unit × s; for an angle
// record the angle itself). τ = m·τ0 spans a window of m + 1 points:
//   mtie(τ)   = max_{i=0}^{N−m} (max_{i≤j≤i+m} x_j − min_{i≤j≤i+m} x_j)   SP 1065 §5.2.16
//   tierms(τ) = sqrt( Σ_{i=0}^{N−m} (x_{i+m} − x_i)² / (N + 1 − m) )      SP 1065 §5.2.17
// n_terms = N + 1 − m windows for both. The phase is taken as it is: a
// frequency offset counts (as in Stable32 and allantools, unlike the Allan family).
//
// mtie is exact (max and min are exact; one subtraction per window, as a
// direct loop does it) in O(N) per τ with a small constant: for a window of
// L = m + 1 points the range maximum is max(M_k[i], M_k[i+L−2^k]) with
// M_k[i] = max(x[i..i+2^k)), k = ⌊log2 L⌋, the levels M_k built one from
// the other as the sorted τ need them (two arrays each for max and min).
#include <cstddef>
#include <span>
#include <vector>

#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

struct TimeIntervalOptions {
  unsigned threads = 0;  // 0: one per hardware thread from 2^18 points, else 1
  // tierms at many factors (more than this many, e.g. --taus all): the sums
  // for m ≥ fft_from_m from FFT lag products (all_tau_sums.hpp) of the phase
  // less its end-to-end line (the line's part added back exactly), O(N log² N)
  // for all m. A factor whose sum is small against the FFT's rounding bound
  // (8·1e-16·log2 N·Σz², > 1e-11 of the sum) is summed directly instead.
  std::size_t fast_above_count = 64;
  std::size_t fft_from_m = 256;
};

// stat = mtie or tierms (RequestError otherwise; DataError for m outside
// 1..N, or fewer than 2 points).
DeviationResult time_interval_error(Statistic stat, std::span<const double> x, double tau0_s,
                                    std::span<const std::size_t> m, const TimeIntervalOptions& options = {});

// The phase x_k = τ0·(S_k + k·ȳ) of a centred record, k = 0..N (x_0 = 0),
// in the rate's unit × s: what the time interval errors of a rate record are of.
std::vector<double> phase_of(const CentredPhase& phase);

}  // namespace resotherm::analysis
