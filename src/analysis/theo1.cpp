#include "resotherm/analysis/theo1.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "resotherm/analysis/tau_grid.hpp"
#include "lane_sum.hpp"
#include "parallel_for.hpp"
#include "theo1_lag_sums.hpp"

namespace resotherm::analysis {
namespace {

constexpr std::size_t block = 1024;        // values of i per job
constexpr std::size_t delta_block = 2048;  // values of δ whose sums per i are added in double (AVX-512)

// The (i, δ) terms t = (S_i − S_{i+h−δ}) + (S_{i+m} − S_{i+h+δ}), h = m/2,
// for i ∈ [i0, i0 + n), n ≤ block: Σ t²/(h − δ).
//
// Without AVX-512: per δ, the sum over i in lanes, divided by h − δ in long
// double.
RESOTHERM_SIMD_CLONES
long double theo1_lanes(const double* si, std::size_t m, std::size_t n) {
  const std::size_t h = m / 2;
  long double total = 0.0L;
  for (std::size_t d = 0; d < h; ++d) {
    const double* a = si + h - d;  // x_{i+h−δ}
    const double* b = si + h + d;  // x_{i+h+δ}
    total += detail::lane_sum(n, [=](std::size_t k) { return (si[k] - a[k]) + (si[k + m] - b[k]); }) /
             static_cast<long double>(h - d);
  }
  return total;
}

#ifdef RESOTHERM_AVX512_KERNELS
// With AVX-512 (1.5× faster at 10⁵ samples): the i in tiles of 16 whose S_i,
// S_{i+m} and sums stay in registers over the δ (each δ reads the two sums
// a, b, which move by one sample per δ: in cache), t² weighted by
// 1/(h − δ) in double, the sums over δ blocks added in long double. The
// rounding differs from theo1_lanes' at the 1e-16 level of the sums (the
// PHASE.DAT and bench deviations print the same).
RESOTHERM_AVX512 long double theo1_tiles(const double* si, std::size_t m, std::size_t n) {
  using detail::double8;
  using detail::load8;
  const std::size_t h = m / 2;
  double w[delta_block];
  long double total = 0.0L;
  for (std::size_t d0 = 0; d0 < h; d0 += delta_block) {
    const std::size_t d1 = std::min(h, d0 + delta_block);
    for (std::size_t d = d0; d < d1; ++d) w[d - d0] = 1.0 / static_cast<double>(h - d);
    std::size_t k0 = 0;
    for (; k0 + 16 <= n; k0 += 16) {
      const double8 xa = load8(si + k0), xb = load8(si + k0 + 8), ya = load8(si + k0 + m),
                    yb = load8(si + k0 + m + 8);
      double8 aa = {}, ab = {};
      for (std::size_t d = d0; d < d1; ++d) {
        const double* a = si + h - d + k0;
        const double* b = si + h + d + k0;
        const double8 ta = (xa - load8(a)) + (ya - load8(b)), tb = (xb - load8(a + 8)) + (yb - load8(b + 8));
        const double8 wd = w[d - d0] - double8{};
        aa += (ta * ta) * wd;
        ab += (tb * tb) * wd;
      }
      long double sum = 0.0L;
      for (int l = 0; l < 8; ++l) sum += static_cast<long double>(aa[l]) + ab[l];
      total += sum;
    }
    for (; k0 < n; ++k0)  // the last i, one at a time
      for (std::size_t d = d0; d < d1; ++d) {
        const double t = (si[k0] - si[k0 + h - d]) + (si[k0 + m] - si[k0 + h + d]);
        total += (t * t) * w[d - d0];
      }
  }
  return total;
}
#endif

long double theo1_range(const double* s, std::size_t m, std::size_t i0, std::size_t n) {
#ifdef RESOTHERM_AVX512_KERNELS
  if (detail::has_avx512()) return theo1_tiles(s + i0, m, n);
#endif
  return theo1_lanes(s + i0, m, n);
}

}  // namespace

DeviationResult theo1_deviation(const CentredPhase& phase, std::span<const std::size_t> m, unsigned threads) {
  const std::size_t n = phase.n_samples();
  DeviationResult r;
  r.statistic = Statistic::theo1;
  r.tau0_s = phase.tau0_s;
  r.m.assign(m.begin(), m.end());
  r.tau_s.resize(m.size());
  r.n_terms.resize(m.size());
  r.deviation.assign(m.size(), 0.0);
  for (std::size_t k = 0; k < m.size(); ++k) {
    r.tau_s[k] = theo1_tau_s(m[k], phase.tau0_s);
    r.n_terms[k] = n_terms(Statistic::theo1, n, m[k]);
  }
  std::vector<long double> total(m.size(), 0.0L);
  if (detail::theo1_lag_sums_pay(n + 1, m)) {
    total = detail::theo1_lag_totals(phase.sums, m, threads);
  } else {
    // Blocks of i, each reading S over [i0, i1 + m], kept in cache across δ.
    std::vector<std::size_t> count(m.size());
    std::size_t terms = 0;
    for (std::size_t k = 0; k < m.size(); ++k) {
      count[k] = n + 1 - m[k];  // values of i
      terms += count[k] * (m[k] / 2);
    }
    total = detail::sums_over_ranges(
        count, [](std::size_t) { return block; }, detail::threads_for_terms(threads, terms),
        [&](std::size_t k, std::size_t i0, std::size_t i1) { return theo1_range(phase.sums.data(), m[k], i0, i1 - i0); });
  }
  for (std::size_t k = 0; k < m.size(); ++k) {
    const long double mm = static_cast<long double>(m[k]);
    const long double var = total[k] / (0.75L * static_cast<long double>(n + 1 - m[k]) * mm * mm);
    r.deviation[k] = static_cast<double>(std::sqrt(std::max(var, 0.0L)));
  }
  return r;
}

}  // namespace resotherm::analysis
