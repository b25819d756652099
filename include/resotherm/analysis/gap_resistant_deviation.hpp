#pragma once
// The gap-resistant overlapping Allan deviation (allantools' gradev, after
// Sesia et al.) of a record with missing values (NaN): the overlapping
// second differences of NIST SP 1065 eq. (10) whose inputs are all present,
// averaged over their count n (not over N − 2m + 1):
//   σ²(τ) = Σ_{i valid} (x_{i+2m} − 2x_{i+m} + x_i)² / (2·n·τ²),  τ = m·τ0.
// Which terms are valid depends on what the record holds:
//   phase  points x_0..x_N (an angle column; allantools' phase data): a term
//          needs its three points x_i, x_{i+m}, x_{i+2m}; the points between
//          them do not enter it;
//   rate   samples y_0..y_{N−1} (x_{k+1} − x_k = τ0·y_k): a term needs all
//          2m samples y_i..y_{i+2m−1} it spans (after a missing rate the
//          phase is unknown relative to the phase before it).
// Without gaps both are oadev term for term. A τ without any valid term has
// n_terms 0 and deviation NaN. Cost: O(N) per τ (the rate form through a
// running count of the missing samples), over the threads.
#include <cstddef>
#include <span>

#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

enum class GapInput { phase, rate };

// σ(τ) of `values` (phase: N + 1 points, the column's unit, σ in that unit
// per s; rate: N samples, σ in their unit) at factors m ≥ 1 with 2m ≤ N
// (DataError otherwise, or for tau0_s ≤ 0); statistic gradev,
// n_terms the valid terms. threads 0 = hardware concurrency.
DeviationResult gap_resistant_deviation(GapInput input, std::span<const double> values, double tau0_s,
                                        std::span<const std::size_t> m, unsigned threads = 0);

// Missing values (NaN) in a record.
std::size_t count_missing(std::span<const double> values) noexcept;

// [begin, end) of the longest stretch without a missing value (the first
// of equal ones; {0, 0} if every value is missing).
struct Stretch {
  std::size_t begin = 0, end = 0;
};
Stretch longest_present_stretch(std::span<const double> values) noexcept;

}  // namespace resotherm::analysis
