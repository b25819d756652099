#pragma once
// Internal to the analysis module: the vectorisable sum of squares the
// deviations' inner loops share.
#include <cstddef>

namespace resotherm::analysis::detail {

// Sum of squares of n terms term(0..n-1) in eight double lanes (short
// chains, vectorisable; eight, so two vector accumulators hide the add's
// latency: 4 lanes left the AVX2 loop waiting on one ymm register), returned
// in long double; callers keep n ≤ a block so the rounding stays ~1e-16
// relative.
template <class Term>
[[gnu::always_inline]] inline long double lane_sum(std::size_t n, Term term) {
  constexpr std::size_t lanes = 8;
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

// Where a loop over lane_sum is built three times (AVX-512F: the eight lanes
// in one register; AVX2: two; baseline: four), chosen at run time: the same
// operations in the same order, no FMA (neither target implies it), so the
// same bits. Not under ThreadSanitizer (GCC 12's ifunc resolver crashes there
// before main).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define RESOTHERM_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define RESOTHERM_SIMD_CLONES
#endif

}  // namespace resotherm::analysis::detail
