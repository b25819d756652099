#pragma once
// Internal to the analysis module: the vectorisable sum of squares the
// deviations' inner loops share.
#include <cstddef>

namespace resotherm::analysis::detail {

// Sum of squares of n terms term(0..n-1) in sixteen double lanes (short
// chains, vectorisable; sixteen, so even AVX-512 has two accumulators to hide
// the add's latency: with 4 lanes the AVX2 loop waited on one register; 8 → 16
// took 10–15 % off mdev and totdev at 10^5 samples), returned in long double;
// callers keep n ≤ a block so the rounding stays ~1e-16 relative.
template <class Term>
[[gnu::always_inline]] inline long double lane_sum(std::size_t n, Term term) {
  constexpr std::size_t lanes = 16;
  double lane[lanes] = {};
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes)
    for (std::size_t l = 0; l < lanes; ++l) {
      const double d = term(i + l);
      lane[l] += d * d;
    }
  for (; i < n; ++i) {
    const double d = term(i);
    lane[0] += d * d;
  }
  long double total = 0.0L;
  for (double v : lane) total += v;
  return total;
}

// Where a loop over lane_sum is built three times (AVX-512F: the sixteen lanes
// in two registers; AVX2: four; baseline: eight), chosen at run time: the same
// operations in the same order, no FMA (neither target implies it), so the
// same bits. Not under ThreadSanitizer (GCC 12's ifunc resolver crashes there
// before main).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define RESOTHERM_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define RESOTHERM_SIMD_CLONES
#endif

}  // namespace resotherm::analysis::detail
