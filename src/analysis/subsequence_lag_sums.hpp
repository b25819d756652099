#pragma once
// Internal to the analysis module: the sums of mtotdev (on phase) and
// htotdev (on rates) at many factors at once, from lag products, for grids
// such as --taus all where the direct sums, O(N·m) per factor, add up to
// O(N³).
//
// One subsequence v_n = v[n..n+L), L = 3m, less its half-average slope s_n
// (x*_j = v_{n+j} − s_n·j; offsets drop out) and extended by even
// reflection, x# = (x* reversed, x*, x* reversed), is a stretch of the
// even extension of x* with period 6m, and its 6m windows are one period.
// So (Parseval in the time domain) with h = (1^m, −2^m, 1^m), the kernel of
// m·z_i, and ρ its circular autocorrelation (period 6m),
//   Σ_{i<6m} (m·z_i)² = 2 Σ_{j,k<L} x*_j x*_k K(j,k),  K(j,k) = ρ(j−k) + ρ(j+k+1).
// Over n, with P_E(u) = Σ_{w<u} v_w v_{w+E}, V the prefix sums of v and
// W(a,k) = Σ_{n<M} V_{n+a} V_{n+k} (M subsequences), this is
//   A − 4·B/(h1·h2) + 2·C·S/(h1·h2)²,
//   A = 2 Σ_{E<L} (2 − [E=0]) Σ_{t<L−E} [ρ(E) + ρ(E+1+2t)] (P_E(t+M) − P_E(t)),
//   B = Σ_a ε_a Σ_{k≤L} λ_k W(a,k),   S = Σ_{a,b} ε_a ε_b W(a,b)  (= h1²h2² Σ_n s_n²),
// a ∈ {L, h2, h1, 0} with ε = (+1, −1, −1, +1) (h1 = ⌊L/2⌋, h2 = ⌈L/2⌉: the
// half sums; s_n = Σ_a ε_a V_{n+a}/(h1·h2)), κ_j = Σ_k K(j,k)·k (the slope's
// cross term is −2 s_n Σ_j κ_j v_{n+j}), λ_k = κ_{k−1} − κ_k (κ_{−1} = κ_L =
// 0: the same sum on V), and C = Σ_{j,k} K(j,k)·j·k. In closed form (checked
// exactly against the definition for m ≤ 8, and the whole of this against
// the direct sums for every m with 3m ≤ n ≤ 25, in rational arithmetic):
//   ρ(c) = r(c) + r(6m − c) for 0 ≤ c ≤ 6m, r the linear autocorrelation:
//   r(d) = 6m − 10|d| (|d| ≤ m), 5|d| − 9m (≤ 2m), 3m − |d| (≤ 3m), 0 beyond;
//   λ_0 = λ_L = 2m³ − m, λ_k = 11k² − 12mk (k ≤ m), −10k² + 30mk − 21m²
//   (k ≤ 2m), 11k² − 54mk + 63m² (k < 3m); C = (11m⁵ − m)/5.
// A's sum over t is taken from G2_E, the prefix sums of the prefix sums of
// P_E, at the points where the second difference of its weight (piecewise
// linear in t) is not zero: the ends and the kinks of ρ at multiples of m.
// So one pass over v and V per lag ≤ 3·(largest m), then a few terms per
// (lag, m) pair: O(N·L + Σ L), and 128·(N + 3) bytes of tables per thread.
// The terms cancel (by up to the square of the subsequences' trend over
// their residual), so every sum and product is carried in two doubles
// (double_double.hpp), the record less a line included (rounded to one
// double, it cost 3e-14 at m = 1 on a drift). Against eq. (27) in binary128:
// ≤ 9e-16 up to 3·10⁴ samples; at 10⁵ 0 from m = 1 000, 2.5e-14 at m = 1,
// where the terms reach ~N⁴ times the result (docs/benchmarks.md). On a
// stronger random walk (y = white + 0.05·walk, 10⁵ samples) 4.4e-11 at
// m = 1, 1.1e-12 at 4, 5.8e-14 at 16, 4e-16 at 50 (the direct sums there:
// 5.5e-14, 3e-15, 1.1e-14, 2e-16). The direct sums are not always the
// better: on a strong drift (3 000 samples, y = 0.5·i + white) they are
// 9.6e-12 off at m = 1, where the lag sums' terms put their rounding ~4e-14.
#include <cstddef>
#include <span>
#include <vector>

namespace resotherm::analysis::detail {

// Σ_n Σ_{i<6m} (m·z_i)² over the v.size() − 3m + 1 subsequences, for each
// m[k] (m non-empty, 1 ≤ m[k] ≤ v.size()/3, m[k] < 2^20): what the direct
// sums of total_deviation.cpp give, rounded less.
std::vector<long double> subsequence_lag_totals(std::span<const double> v, std::span<const std::size_t> m,
                                                unsigned threads);

// Whether the lag sums cost less than the direct ones for these factors
// over n points (a grid's choice, not a τ's); false beyond their range.
bool subsequence_lag_sums_pay(std::size_t n, std::span<const std::size_t> m);

}  // namespace resotherm::analysis::detail
