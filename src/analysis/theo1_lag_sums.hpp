#pragma once
// Internal to the analysis module: Thêo1's double sums (theo1.hpp) at many
// even factors at once, from lag products of S, for grids such as --taus
// all where the direct sums, O(N·m/2) per factor, add up to O(N³).
//
// With h = m/2, count = N + 1 − m and t = S_a − S_b + S_c − S_d (a = i,
// b = i+h−δ, c = i+m, d = i+h+δ), Σ_i t² is ten sums
//   Q(α, L) = Σ_{i<count} S_{i+α} S_{i+α+L} = P_L(α + count) − P_L(α),
// P_L(u) = Σ_{v<u} S_v S_{v+L}: one pass over S per lag L ≤ the largest m,
// then a few terms per (L, m) pair. The expanded squares cancel (their
// sums are up to ~(N/m)³ times Σ t² on random-walk FM), so every product
// and sum is an error-free transform carried in two doubles (Ogita, Rump
// and Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput. 26, 2005:
// Dot2, twice the working precision). Against SP 1065 eq. (30) in binary128
// (bench/make_adev_csv.py records, white + random-walk FM): ≤ 1.7e-16
// relative at 10⁴ samples, ≤ 7e-16 at 10⁵, m from 10 to N − 10.
#include <cstddef>
#include <span>
#include <vector>

namespace resotherm::analysis::detail {

// Σ_i Σ_{δ<h} t²/(h − δ) for each m[k] (even, 2 ≤ m[k] ≤ s.size() − 1).
std::vector<long double> theo1_lag_totals(std::span<const double> s, std::span<const std::size_t> m,
                                          unsigned threads);

// Whether the lag sums cost less than the direct ones for these factors of
// n_phase points (a grid's choice, not a τ's: the two agree to ~1e-15).
bool theo1_lag_sums_pay(std::size_t n_phase, std::span<const std::size_t> m);

}  // namespace resotherm::analysis::detail
