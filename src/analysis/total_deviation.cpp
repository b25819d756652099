#include "resotherm/analysis/total_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/tau_grid.hpp"
#include "lane_sum.hpp"
#include "parallel_for.hpp"
#include "result_frame.hpp"
#include "subsequence_lag_sums.hpp"
#include "totdev_of_sums.hpp"

namespace resotherm::analysis {
namespace {

// x*_{i−m} − 2x*_i + x*_{i+m} (eq. (25)), c[i] = x*_i.
inline double totvar_term(const double* c, std::size_t i, std::size_t m) {
  const double* base = c - m;
  return (base[i + 2 * m] - base[i + m]) - (base[i + m] - base[i]);
}

#ifdef RESOTHERM_AVX512_KERNELS
// A doubling chain m_0, 2m_0, … of totdev's sums (the chains of
// allan_deviation.cpp): the centre point loaded once for every m.
struct TotdevChain {
  const double* c;
  const std::size_t* m;
  [[gnu::always_inline]] RESOTHERM_AVX512 detail::double8 start(std::size_t i) const { return detail::load8(c + i); }
  [[gnu::always_inline]] RESOTHERM_AVX512 detail::double8 next(const detail::double8& v0, int k,
                                                               std::size_t i) const {
    const detail::double8 a = detail::load8(c + i - m[k]), b = detail::load8(c + i + m[k]);
    return (b - v0) - (v0 - a);
  }
  double term(int k, std::size_t i) const { return totvar_term(c, i, m[k]); }
};

template <int G>
RESOTHERM_AVX512 void totvar_chain(const double* c, const std::size_t* m, std::size_t len, long double* out) {
  detail::chain_lane_sums<G>(len, TotdevChain{c, m}, out);
}

#endif

constexpr std::size_t totvar_block = 2048;

// out[k] = Σ_{i∈[i0,i1)} totvar_term(c, i, m[k])², k < g, over the
// reflected sums, block by block: g ≤ 4 factors that double (one chain,
// AVX-512) or one.
RESOTHERM_SIMD_CLONES
void totvar_range(const double* c, const std::size_t* m, std::size_t g, std::size_t i0, std::size_t i1,
                  long double* out) {
  for (std::size_t b0 = i0; b0 < i1; b0 += totvar_block) {
    const std::size_t len = std::min(totvar_block, i1 - b0);
#ifdef RESOTHERM_AVX512_KERNELS
    if (g == 2) totvar_chain<2>(c + b0, m, len, out);
    else if (g == 3) totvar_chain<3>(c + b0, m, len, out);
    else if (g == 4) totvar_chain<4>(c + b0, m, len, out);
    else
#else
    static_cast<void>(g);  // always 1 here
#endif
      out[0] += detail::lane_sum(len, [=](std::size_t i) { return totvar_term(c + b0, i, m[0]); });
  }
}

// out[0] += the sums over [a, b) of one m's terms where x*_{i−m} (below)
// or x*_{i+m} (above) is a reflection (eq. (25): x*_{−j} = 2x_0 − x_j,
// x*_{N+j} = 2x_N − x_{N−j}), block by block as totvar_range.
RESOTHERM_SIMD_CLONES
void reflected_range(const double* c, std::size_t n, std::size_t m, std::size_t a, std::size_t b, bool below,
                     bool above, long double* out) {
  const double low = 2 * c[0], high = 2 * c[n];
  const auto sum = [&](auto term) {
    for (std::size_t b0 = a; b0 < b; b0 += totvar_block)
      out[0] += detail::lane_sum(std::min(totvar_block, b - b0), [=](std::size_t k) { return term(b0 + k); });
  };
  const auto second = [c](double lo, std::size_t i, double hi) { return (hi - c[i]) - (c[i] - lo); };
  if (below && above)
    sum([=](std::size_t i) { return second(low - c[m - i], i, high - c[2 * n - i - m]); });
  else if (below)
    sum([=](std::size_t i) { return second(low - c[m - i], i, c[i + m]); });
  else
    sum([=](std::size_t i) { return second(c[i - m], i, high - c[2 * n - i - m]); });
}

// totvar_range over x* read from S itself (c[0..n]): a stretch of i whose
// terms read no reflection for any m of the chain goes to totvar_range,
// else each m's stretch is cut where its reads of x* leave [0, n].
void totvar_part(const double* c, std::size_t n, const std::size_t* m, std::size_t g, std::size_t i0, std::size_t i1,
                 long double* out) {
  if (i0 >= m[g - 1] && i1 - 1 + m[g - 1] <= n) {  // the chain's m ascend
    totvar_range(c, m, g, i0, i1, out);
    return;
  }
  for (std::size_t k = 0; k < g; ++k) {
    std::size_t cut[] = {i0, std::clamp(m[k], i0, i1), std::clamp(n + 1 - m[k], i0, i1), i1};
    if (cut[1] > cut[2]) std::swap(cut[1], cut[2]);
    for (int r = 0; r < 3; ++r) {
      const std::size_t a = cut[r], b = cut[r + 1];
      if (a == b) continue;
      const bool below = a < m[k], above = a + m[k] > n;
      if (below || above)
        reflected_range(c, n, m[k], a, b, below, above, out + k);
      else
        totvar_range(c, m + k, 1, a, b, out + k);
    }
  }
}

constexpr std::size_t chunk_positions = 512;  // positions i per stretch

// One chunk of subsequences of mtotdev (phase) or htotdev (rates), each
// v[n..n+L), L = 3m: the sum over them of Σ_{j<6m} (m·z_j)², z_j as in the
// header. Offsets of v are irrelevant (the extension of a constant has zero
// second differences), so each subsequence is taken relative to its first
// sample. g: prefix sums of v − c over the chunk's samples, c a nearby
// sample, and dv[u] = v[n] − c for subsequence u = n − (chunk start); so
// X'_u(k) = Σ_{i<k} (v_{n+i} − v_n) = (g[u+k] − g[u]) − k·dv[u], and
// X_u(k) = X'_u(k) − slope_u·k(k−1)/2 is the subsequence less its
// half-average trend. F, the prefix sums of the reflected extension
// x# = (x0 reversed, x0, x0 reversed), is X in regime R = q / L:
// X(L) − X(L−q) (q ≤ L), X(L) + X(q−L) (q ≤ 2L), 3X(L) − X(3L−q), and m·z_i
// its third difference at lag m: Σ_t c_t·F(i + t·m), c = (−1, 3, −3, 1).
// With the four regimes fixed, that is
//   m·z_i = Σ_t w_t·g[u+k_t] + (A·X_u(L) − B·g[u]) − K_i·dv[u] − T_i·slope_u,
// w_t = c_t·(±1 by regime), k_t the argument of X, A and B constants of the
// regimes, K_i = Σ w_t·k_t and T_i = Σ w_t·k_t(k_t−1)/2 exact integers.
// Nothing per subsequence is stored but dv, slope and X(L): the terms are
// taken position by position, each for every subsequence of the chunk, a
// loop along n over contiguous sums that vectorises (building X, 3m values,
// for one subsequence at a time and reading it back took 2.5× as long:
// docs/benchmarks.md).
struct ChunkSums {
  const double* g;
  const double* dv;
  const double* slope;
  const double* xl;  // X_u(L)
  std::size_t count;
  std::size_t m;
};

// k, the argument of X for the point q in regime R, and its sign in F (also
// the step of k as q grows: X(L − q), X(q − L), X(3L − q)).
template <int R>
constexpr std::size_t x_index(std::size_t L, std::size_t q) {
  return R == 0 ? L - q : R == 1 ? q - L : 3 * L - q;
}
template <int R>
constexpr int x_sign = R == 1 ? 1 : -1;

// The terms i ∈ [i0, i0 + len) of one stretch where the four points
// i + t·m stay in regimes R0..R3.
template <int R0, int R1, int R2, int R3>
struct Stretch {
  static constexpr int w0 = -x_sign<R0>, w1 = 3 * x_sign<R1>, w2 = -3 * x_sign<R2>, w3 = x_sign<R3>;
  static constexpr double A = -(R0 == 2 ? 3 : 1) + 3 * (R1 == 2 ? 3 : 1) - 3 * (R2 == 2 ? 3 : 1) + (R3 == 2 ? 3 : 1);
  static constexpr double B = w0 + w1 + w2 + w3;
  static constexpr std::ptrdiff_t d0 = x_sign<R0>, d1 = x_sign<R1>, d2 = x_sign<R2>, d3 = x_sign<R3>;
  const double* g[4];  // g + k_t(i0)
  const double* K;     // K_i, T_i for i0 + r, r < len
  const double* T;
  std::size_t len;

  Stretch(const ChunkSums& c, std::size_t i0, std::size_t n, double* k_scratch, double* t_scratch)
      : K(k_scratch), T(t_scratch), len(n) {
    const std::size_t L = 3 * c.m, m = c.m;
    const std::size_t k[4] = {x_index<R0>(L, i0), x_index<R1>(L, i0 + m), x_index<R2>(L, i0 + 2 * m),
                              x_index<R3>(L, i0 + 3 * m)};
    for (int t = 0; t < 4; ++t) g[t] = c.g + k[t];
    const auto tri = [](long long j) { return j * (j - 1) / 2; };
    for (std::size_t r = 0; r < n; ++r) {
      const long long d = static_cast<long long>(r);
      const long long k0 = static_cast<long long>(k[0]) + x_sign<R0> * d, k1 = static_cast<long long>(k[1]) + x_sign<R1> * d,
                      k2 = static_cast<long long>(k[2]) + x_sign<R2> * d, k3 = static_cast<long long>(k[3]) + x_sign<R3> * d;
      k_scratch[r] = static_cast<double>(w0 * k0 + w1 * k1 + w2 * k2 + w3 * k3);
      t_scratch[r] = static_cast<double>(w0 * tri(k0) + w1 * tri(k1) + w2 * tri(k2) + w3 * tri(k3));
    }
  }
  // m·z_i of subsequence u, r = i − i0; q = A·X_u(L) − B·g[u].
  [[gnu::always_inline]] double term(std::size_t r, std::size_t u, double q, double dv, double slope) const {
    const std::ptrdiff_t d = static_cast<std::ptrdiff_t>(r), v = static_cast<std::ptrdiff_t>(u);
    const double gw = (w0 * g[0][d0 * d + v] + w1 * g[1][d1 * d + v]) + (w2 * g[2][d2 * d + v] + w3 * g[3][d3 * d + v]);
    return ((gw + q) - K[r] * dv) - T[r] * slope;
  }
};

#ifdef RESOTHERM_AVX512_KERNELS
// term() for the eight subsequences at p_t (the sums g at their k_t).
template <class S>
[[gnu::always_inline]] RESOTHERM_AVX512 inline detail::double8 tile_term(const double* p0, const double* p1,
                                                                         const double* p2, const double* p3,
                                                                         detail::double8 q, detail::double8 K,
                                                                         detail::double8 dv, detail::double8 T,
                                                                         detail::double8 slope) {
  detail::double8 a0, a1, a2, a3;
  __builtin_memcpy(&a0, p0, sizeof a0);
  __builtin_memcpy(&a1, p1, sizeof a1);
  __builtin_memcpy(&a2, p2, sizeof a2);
  __builtin_memcpy(&a3, p3, sizeof a3);
  const detail::double8 gw = (S::w0 * a0 + S::w1 * a1) + (S::w2 * a2 + S::w3 * a3);
  return ((gw + q) - K * dv) - T * slope;
}

// Σ_r term² into acc[u] (zero on entry) for the subsequences u of whole
// tiles of 16: their q, dv, slope and sums stay in registers over the
// stretch, and each term reads only the four sums g (in cache: they move by
// one sample per r). Returns the first u not done.
template <class S>
RESOTHERM_AVX512 std::size_t add_tiles(const S& s, const ChunkSums& c, const double* q, double* acc) {
  using detail::double8;
  using detail::load8;
  std::size_t u0 = 0;
  for (; u0 + 16 <= c.count; u0 += 16) {
    const double8 qa = load8(q + u0), qb = load8(q + u0 + 8), da = load8(c.dv + u0), db = load8(c.dv + u0 + 8),
                  sa = load8(c.slope + u0), sb = load8(c.slope + u0 + 8);
    double8 aa = {}, ab = {};
    const double *p0 = s.g[0] + u0, *p1 = s.g[1] + u0, *p2 = s.g[2] + u0, *p3 = s.g[3] + u0;
    for (std::size_t r = 0; r < s.len; ++r) {
      const double8 K = s.K[r] - double8{}, T = s.T[r] - double8{};
      const double8 za = tile_term<S>(p0, p1, p2, p3, qa, K, da, T, sa),
                    zb = tile_term<S>(p0 + 8, p1 + 8, p2 + 8, p3 + 8, qb, K, db, T, sb);
      aa += za * za;
      ab += zb * zb;
      p0 += S::d0;
      p1 += S::d1;
      p2 += S::d2;
      p3 += S::d3;
    }
    __builtin_memcpy(acc + u0, &aa, sizeof aa);
    __builtin_memcpy(acc + u0 + 8, &ab, sizeof ab);
  }
  return u0;
}
#endif

// acc[u] = Σ_r term(r, u)² over a stretch, every subsequence of the chunk
// (acc zero on entry); q: scratch for their q values. With AVX-512 in tiles
// of 16 (add_tiles), the rest position by position along u (vectorised by
// the clones of chunk_total): the same operations in the same order, so the
// same bits.
template <class S>
[[gnu::always_inline]] inline void add_stretch(const S& s, const ChunkSums& c, double* __restrict q,
                                               double* __restrict acc) {
  const std::size_t n = c.count;
  for (std::size_t u = 0; u < n; ++u) q[u] = S::A * c.xl[u] - S::B * c.g[u];
  std::size_t u0 = 0;
#ifdef RESOTHERM_AVX512_KERNELS
  if (detail::has_avx512()) u0 = add_tiles(s, c, q, acc);
#endif
  const double* __restrict dv = c.dv;
  const double* __restrict slope = c.slope;
  for (std::size_t r = 0; r < s.len; ++r)
    for (std::size_t u = u0; u < n; ++u) {
      const double z = s.term(r, u, q[u], dv[u], slope[u]);
      acc[u] += z * z;
    }
}

// Σ over the chunk's subsequences, in stretches of ≤ chunk_positions
// positions i whose sums per subsequence are added in long double.
RESOTHERM_SIMD_CLONES
long double chunk_total(const ChunkSums& c, double* acc, double* q, double* k_scratch, double* t_scratch) {
  const std::size_t m = c.m;
  // Half the terms: x# is even about 3m − ½ and about 6m − ½ and the kernel
  // (+1, −2, +1 boxes) is symmetric, so z_j = z_{3m−j} for j ≤ 3m and
  // z_j = z_{9m−j} for 3m ≤ j ≤ 6m (z_{3m} = z_{6m} = z_0). The sum is twice
  // that over j < H and 3m < j < 3m + H, H = ⌊(3m−1)/2⌋ + 1, plus the
  // midpoints 1.5m and 4.5m once when m is even. Segment s = i / m holds the
  // points i + t·m in regimes (s + t) / 3; H > m, 3m + H ≤ 5m.
  const std::size_t H = (3 * m - 1) / 2 + 1;
  long double total = 0.0L;
  const auto segment = [&]<int R0, int R1, int R2, int R3>(std::size_t i0, std::size_t i1, long double weight) {
    for (std::size_t b = i0; b < i1; b += chunk_positions) {
      std::fill(acc, acc + c.count, 0.0);
      add_stretch(Stretch<R0, R1, R2, R3>(c, b, std::min(i1, b + chunk_positions) - b, k_scratch, t_scratch), c, q, acc);
      long double sum = 0.0L;
      for (std::size_t u = 0; u < c.count; ++u) sum += acc[u];
      total += weight * sum;
    }
  };
  segment.template operator()<0, 0, 0, 1>(0, m, 2);
  segment.template operator()<0, 0, 1, 1>(m, H, 2);
  segment.template operator()<1, 1, 1, 2>(3 * m + 1, 4 * m, 2);
  segment.template operator()<1, 1, 2, 2>(4 * m, 3 * m + H, 2);
  if (m % 2 == 0) {
    segment.template operator()<0, 0, 1, 1>(3 * m / 2, 3 * m / 2 + 1, 1);
    segment.template operator()<1, 1, 2, 2>(9 * m / 2, 9 * m / 2 + 1, 1);
  }
  return total;
}

// Σ over the M subsequences of v (length ≥ M + 3m − 1), in fixed chunks
// taken by the threads and added in chunk order (the same bits for any
// thread count). A chunk's subsequences share one prefix sum g over its
// samples (relative to its first, so g stays on the scale of the local
// variation).
long double subsequences_total(const std::vector<double>& v, std::size_t m, std::size_t count, unsigned threads) {
  constexpr std::size_t chunk = 256;  // the chunk's per-subsequence values and sums stay in L1
  const std::size_t chunks = (count + chunk - 1) / chunk;
  const std::size_t L = 3 * m;
  const std::size_t h1 = L / 2, h2 = (L + 1) / 2;  // first half [0,h1), last half [h2,L)
  std::vector<long double> part(chunks, 0.0L);
  const unsigned t = static_cast<unsigned>(std::min<std::size_t>(threads, chunks));
  detail::parallel_for(chunks, t, [&](std::size_t c) {
    // O(L) to fill, against O(256·L) of work in the chunk.
    const std::size_t a = c * chunk, n = std::min(count, a + chunk) - a;
    std::vector<double> prefix(n + L), per(5 * n + 2 * chunk_positions);
    double *dv = per.data(), *slope = dv + n, *xl = slope + n, *acc = xl + n, *q = acc + n, *kt = q + n;
    const double ref = v[a];
    double* g = prefix.data();
    g[0] = 0.0;
    for (std::size_t i = 0; i + 1 < n + L; ++i) g[i + 1] = g[i] + (v[a + i] - ref);
    for (std::size_t u = 0; u < n; ++u) {
      dv[u] = v[a + u] - ref;
      const auto raw = [&](std::size_t k) { return (g[u + k] - g[u]) - static_cast<double>(k) * dv[u]; };
      // Half-average slope: the half means are h2 points apart (odd L skips the middle one).
      const double s1 = raw(h1), s2 = raw(L) - raw(h2);
      slope[u] = (s2 - s1) / static_cast<double>(h1) / static_cast<double>(h2);
      const double Ld = static_cast<double>(L);
      xl[u] = raw(L) - slope[u] * (Ld * (Ld - 1.0) * 0.5);
    }
    part[c] = chunk_total({g, dv, slope, xl, n, m}, acc, q, kt, kt + chunk_positions);
  });
  long double total = 0.0L;
  for (long double p : part) total += p;
  return total;
}

}  // namespace

namespace detail {

void totdev_of_sums(const double* c, std::size_t n_phase, DeviationResult& r, unsigned threads_in) {
  const std::span<const std::size_t> m = r.m;
  // Jobs of (chunk of i, chain of τ), chunk-major so the τ of one chunk
  // share its stretch of x* in cache; the parts added in chunk order: the
  // same bits for any thread count (and with or without chains).
  std::vector<std::size_t> first;  // where each chain of m starts
  for (std::size_t i = 0; i < m.size(); ++i)
    if (!has_avx512() || i == 0 || m[i] != 2 * m[i - 1] || i - first.back() == 4) first.push_back(i);
  first.push_back(m.size());
  constexpr std::size_t chunk = std::size_t{1} << 15;
  const std::size_t terms = n_phase - 2, chunks = (terms + chunk - 1) / chunk, chains = first.size() - 1;
  std::vector<long double> part(chunks * m.size(), 0.0L);
  parallel_for(chunks * chains, threads_for_terms(threads_in, terms * m.size()), [&](std::size_t job) {
    const std::size_t k = job / chains, j = job % chains;
    totvar_part(c, n_phase - 1, m.data() + first[j], first[j + 1] - first[j], 1 + k * chunk,
                1 + std::min(terms, (k + 1) * chunk), part.data() + k * m.size() + first[j]);
  });
  const long double n = static_cast<long double>(n_phase - 2);
  for (std::size_t i = 0; i < m.size(); ++i) {
    long double sum = 0.0L;
    for (std::size_t k = 0; k < chunks; ++k) sum += part[k * m.size() + i];
    const long double mm = static_cast<long double>(m[i]);
    r.deviation[i] = static_cast<double>(std::sqrt(sum / (2.0L * mm * mm * n)));
  }
}

}  // namespace detail

bool is_total(Statistic stat) noexcept {
  return stat == Statistic::totdev || stat == Statistic::mtotdev || stat == Statistic::ttotdev ||
         stat == Statistic::htotdev;
}

double totdev_bias_factor(int alpha, std::size_t m, std::size_t n_samples) noexcept {
  const double a = alpha == -1 ? 1.0 / (3.0 * std::log(2.0)) : alpha <= -2 ? 0.75 : 0.0;
  return std::sqrt(1.0 - a * static_cast<double>(m) / static_cast<double>(n_samples + 1));
}

double htotdev_bias_factor(int alpha) noexcept {
  static constexpr double a[] = {-0.005, -0.149, -0.229, -0.283, -0.321};  // α = 0, −1, …, −4
  if (alpha > 0) return 1.0;
  return std::sqrt(1.0 + a[std::min(-alpha, 4)]);
}

DeviationResult total_deviation(Statistic stat, const CentredPhase& phase, std::span<const std::size_t> m,
                                unsigned threads_in) {
  const std::size_t n = phase.n_samples();
  const std::size_t n_phase = n + 1;
  const unsigned threads = detail::default_threads(threads_in);
  DeviationResult r = detail::result_frame(stat, phase, m);
  if (m.empty()) return r;
  const std::vector<double>& s = phase.sums;
  switch (stat) {
    case Statistic::totdev: {
      detail::totdev_of_sums(s.data(), n_phase, r, threads_in);
      return r;
    }
    case Statistic::mtotdev:
    case Statistic::ttotdev:
    case Statistic::htotdev: {
      std::vector<double> rate;  // htotdev works on the rates themselves
      if (stat == Statistic::htotdev) {
        rate.resize(n);
        for (std::size_t i = 0; i < n; ++i) rate[i] = s[i + 1] - s[i];
      }
      const std::vector<double>& v = stat == Statistic::htotdev ? rate : s;
      std::vector<long double> lag_totals;  // a grid such as --taus all: from lag products
      if (detail::subsequence_lag_sums_pay(v.size(), m)) lag_totals = detail::subsequence_lag_totals(v, m, threads_in);
      for (std::size_t i = 0; i < m.size(); ++i) {
        const long double mm = static_cast<long double>(m[i]);
        const long double count = static_cast<long double>(r.n_terms[i]);
        const auto sum = [&] { return lag_totals.empty() ? subsequences_total(v, m[i], r.n_terms[i], threads) : lag_totals[i]; };
        long double var = 0.0L;
        if (stat == Statistic::htotdev && m[i] == 1) {  // Stable32: the overlapping HDEV at m = 1
          const std::size_t one[] = {1};
          r.deviation[i] = deviation(Statistic::ohdev, phase, one, {.threads = threads}).deviation[0];
          continue;
        }
        if (stat == Statistic::htotdev)
          var = sum() / (36.0L * mm * mm * mm * count);
        else  // (m·z)² summed: /(m²·6m) per subsequence, /(2m²·M) over them (x = τ0·S, τ = m·τ0)
          var = sum() / (12.0L * mm * mm * mm * mm * mm * count);
        double sigma = static_cast<double>(std::sqrt(std::max(var, 0.0L)));
        if (stat == Statistic::ttotdev) sigma *= static_cast<double>(m[i]) * phase.tau0_s / std::sqrt(3.0);
        r.deviation[i] = sigma;
      }
      return r;
    }
    default: return r;
  }
}

}  // namespace resotherm::analysis
