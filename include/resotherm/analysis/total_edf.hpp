#pragma once
// Equivalent degrees of freedom of the total family and Thêo1, for the χ²
// intervals of confidence.hpp (confidence_intervals() calls this for them).
// T/τ = (N + 1)/m for N rate samples (N + 1 phase points, as Stable32).
//
// totdev  α ≤ 0: b·(T/τ) − c, SP 1065 §5.2.11 (Howe's totvar edf):
//         (b, c) = (1.50, 0), (1.17, 0.22), (0.93, 0.36) for α = 0, −1, −2;
//         α > 0 (phase noise, no totvar formula): SP 1065 Table 5, as
//         allantools and, to within 1.5 % (α = 2) and 5 % (α = 1), Stable32.
// mtotdev, ttotdev: m < 10: Greenhall–Riley for MVAR (what Stable32 prints,
//         to 1 %); m ≥ 10: b·(T/τ) − c, SP 1065 §5.2.12, (b, c) = (1.90, 2.10),
//         (1.20, 1.40), (1.10, 1.20), (0.85, 0.50), (0.75, 0.31) for α = 2..−2.
//         Stable32 prints 19–35 % more there (its formula is not published).
// htotdev m ≥ 10 and α ∈ {0, −1, −2}: (T/τ)/(b0 + b1·τ/T), the Htot edf of
//         Howe et al. (SP 1065 §5.2.14), (b0, b1) = (0.546, 1.41), (0.667,
//         2.00), (0.909, 1.00) (WFM checked against Stable32 at m = 16);
//         otherwise SP 1065 Table 5 with α clamped to [−2, 2] (Stable32 to
//         within 2.3 % on PHASE.DAT at m ≤ 8; no published formula).
// theo1   the Thêo1 edf of Howe and Peppler (2003), SP 1065 §5.2.15, with
//         r = τ/τ0 = 0.75·m and N = N_phase = n_samples + 1 points, α
//         clamped to [−2, 2]. Stable32's Thêo1 tables print no interval:
//         checked against the published formulas and by Monte Carlo
//         (tests/analysis/total_deviation_test.cpp).
#include <cstddef>

#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

// RequestError for a statistic outside the total family and Thêo1.
double total_edf(Statistic stat, int alpha, std::size_t m, std::size_t n_samples);

}  // namespace resotherm::analysis
