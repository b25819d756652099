#pragma once
// Internal to the analysis module: the builds of a hot loop for several
// instruction sets, chosen at run time (GCC's target_clones), and the
// AVX-512F kernels' switch.
namespace resotherm::analysis::detail {

// RESOTHERM_SIMD_CLONES: where a loop over lane_sum (lane_sum.hpp) is built
// three times (AVX-512F: the sixteen lanes in two registers; AVX2: four;
// baseline: eight), chosen at run time: the same operations in the same
// order, no FMA (neither target implies it), so the same bits. Not under ThreadSanitizer (GCC 12's ifunc resolver crashes there
// before main).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define RESOTHERM_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
// For the double-double sums (double_double.hpp): levels that have FMA, so
// TwoProduct is one instruction, not a call to libm's fma (exact either way,
// and -ffp-contract=off keeps the other operations as written: the same bits).
#define RESOTHERM_FMA_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define RESOTHERM_AVX512 __attribute__((target("avx512f")))
#define RESOTHERM_AVX512_KERNELS 1
inline bool has_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}
#else
#define RESOTHERM_SIMD_CLONES
#define RESOTHERM_FMA_CLONES
#define RESOTHERM_AVX512
inline bool has_avx512() { return false; }
#endif

}  // namespace resotherm::analysis::detail
