#pragma once
// Internal to the analysis module: the vectorisable sum of squares the
// deviations' inner loops share.
#include <cstddef>

#include "target_clones.hpp"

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

#ifdef RESOTHERM_AVX512_KERNELS  // (only where they can run: GCC on x86-64)
// lane_sum for G sums at once, over the same n positions: chain.start(i)
// gives the state of the 8 positions i..i+7 (loads every sum shares) and
// chain.next(state, k, i) sum k's 8 terms there (reusing the state's loads,
// e.g. a point at lag 2m that is the next sum's lag m); chain.term(k, i)
// one term. The lanes hold what lane_sum's would, added in the same order:
// the same bits as G calls of lane_sum, with fewer loads. For the AVX-512F
// kernels (RESOTHERM_AVX512: 8 doubles a register, 16 lanes two of them).
using double8 = double __attribute__((vector_size(64)));

// The asm pins the value in a register: without it GCC reloads a shared
// point from memory at each use (a memory operand), which undoes the chain.
[[gnu::always_inline]] RESOTHERM_AVX512 inline double8 load8(const double* p) {
  double8 v;
  __builtin_memcpy(&v, p, sizeof v);
  asm("" : "+v"(v));
  return v;
}

template <int G, class Chain>
[[gnu::always_inline]] RESOTHERM_AVX512 inline void chain_lane_sums(std::size_t n, const Chain& chain, long double* out) {
  double8 acc[G][2] = {};
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16)
    for (std::size_t h = 0; h < 2; ++h) {
      auto state = chain.start(i + 8 * h);
#pragma GCC unroll 8
      for (int k = 0; k < G; ++k) {
        const double8 d = chain.next(state, k, i + 8 * h);
        acc[k][h] += d * d;
      }
    }
  for (int k = 0; k < G; ++k) {
    double lane[16];
    for (int l = 0; l < 8; ++l) {
      lane[l] = acc[k][0][l];
      lane[8 + l] = acc[k][1][l];
    }
    for (std::size_t j = i; j < n; ++j) {
      const double d = chain.term(k, j);
      lane[0] += d * d;
    }
    long double total = 0.0L;
    for (double v : lane) total += v;
    out[k] += total;
  }
}
#endif

}  // namespace resotherm::analysis::detail
