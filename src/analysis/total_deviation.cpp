#include "resotherm/analysis/total_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/tau_grid.hpp"
#include "lane_sum.hpp"
#include "parallel_for.hpp"
#include "result_frame.hpp"
#include "totdev_of_padded.hpp"

namespace resotherm::analysis {
namespace {

unsigned threads_or_default(unsigned threads) {
  return threads ? threads : std::max(1u, std::thread::hardware_concurrency());
}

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

// F(q), q = 0..3L, the prefix sums of the extension x# = (x0 reversed, x0,
// x0 reversed), from the prefix sums X of x0, in regime R = q / L:
// X(L) − X(L−q) (q ≤ L), X(L) + X(q−L) (q ≤ 2L), 3X(L) − X(3L−q).
template <int R>
[[gnu::always_inline]] inline double extension_sum(const double* X, double XL, std::size_t L, std::size_t q) {
  if constexpr (R == 0) return XL - X[L - q];
  else if constexpr (R == 1) return XL + X[q - L];
  else return 3 * XL - X[3 * L - q];
}

// Σ (m·z_i)² for i in [i0, i1), where the four points i + t·m are in
// regimes R0..R3 throughout: m·z_i = third difference of F at lag m.
template <int R0, int R1, int R2, int R3>
[[gnu::always_inline]] inline long double terms_sum(const double* X, double XL, std::size_t m, std::size_t i0,
                                                    std::size_t i1) {
  const std::size_t L = 3 * m;
  return detail::lane_sum(i1 - i0, [=](std::size_t r) {
    const std::size_t i = i0 + r;
    return (extension_sum<R3>(X, XL, L, i + 3 * m) - extension_sum<R0>(X, XL, L, i)) -
           3.0 * (extension_sum<R2>(X, XL, L, i + 2 * m) - extension_sum<R1>(X, XL, L, i + m));
  });
}

// One subsequence v[0..L), L = 3m, of mtotdev (phase) or htotdev (rates):
// Σ_{j<6m} (m·z_j)², z_j as in the header. Offsets of v are irrelevant (the
// extension of a constant has zero second differences), so v is taken
// relative to v[0] for precision. g: prefix sums of v − c over a stretch
// that holds the subsequence, c a nearby sample (g[k] − g[0] = Σ_{i<k} v_i −
// k·c), and dv = v[0] − c; so X'(k) = Σ_{i<k} (v_i − v[0]) = g[k] − g[0] −
// k·dv is O(1) each, and no serial sum runs per subsequence. F is not
// stored: the terms read X (L + 1 doubles, in L2 with g up to L ≈ 5·10^4)
// in segments whose four points each stay in one reflection regime.
// scratch: ≥ L + 1 doubles.
RESOTHERM_SIMD_CLONES
long double subsequence_sum(const double* g, double dv, std::size_t m, double* scratch) {
  const std::size_t L = 3 * m;
  const std::size_t h1 = L / 2, h2 = (L + 1) / 2;  // first half [0,h1), last half [h2,L)
  const auto raw = [=](std::size_t k) { return (g[k] - g[0]) - static_cast<double>(k) * dv; };
  // Half-average slope: the half means are h2 points apart (odd L skips the middle one).
  const double s1 = raw(h1), s2 = raw(L) - raw(h2);
  const double slope = (s2 - s1) / static_cast<double>(h1) / static_cast<double>(h2);
  // X(k) = Σ_{i<k} x0_i, x0_i = (v_i − v_0) − slope·i: X'(k) − slope·k(k−1)/2.
  // (k as int: the conversion vectorises; L < 2^31 since N is.)
  double* X = scratch;  // L + 1 values
  const int n_x = static_cast<int>(L + 1);
  for (int k = 0; k < n_x; ++k) {
    const double kd = static_cast<double>(k);
    X[k] = ((g[k] - g[0]) - kd * dv) - slope * (kd * (kd - 1.0) * 0.5);
  }
  const double XL = X[L];
  // Half the terms: x# is even about 3m − ½ and about 6m − ½ and the kernel
  // (+1, −2, +1 boxes) is symmetric, so z_j = z_{3m−j} for j ≤ 3m and
  // z_j = z_{9m−j} for 3m ≤ j ≤ 6m (z_{3m} = z_{6m} = z_0). The sum is twice
  // that over j < H and 3m < j < 3m + H, H = ⌊(3m−1)/2⌋ + 1, plus the
  // midpoints 1.5m and 4.5m once when m is even. Segment s = i / m holds the
  // points i + t·m in regimes (s + t) / 3; H > m, 3m + H ≤ 5m.
  const std::size_t H = (3 * m - 1) / 2 + 1;
  const long double half = terms_sum<0, 0, 0, 1>(X, XL, m, 0, m) + terms_sum<0, 0, 1, 1>(X, XL, m, m, H) +
                           terms_sum<1, 1, 1, 2>(X, XL, m, 3 * m + 1, 4 * m) +
                           terms_sum<1, 1, 2, 2>(X, XL, m, 4 * m, 3 * m + H);
  long double mid = 0.0L;
  if (m % 2 == 0)
    mid = terms_sum<0, 0, 1, 1>(X, XL, m, 3 * m / 2, 3 * m / 2 + 1) +
          terms_sum<1, 1, 2, 2>(X, XL, m, 9 * m / 2, 9 * m / 2 + 1);
  return 2.0L * half + mid;
}

// Σ over the M subsequences of v (length ≥ M + 3m − 1), in fixed chunks
// taken by the threads and added in chunk order (the same bits for any
// thread count). A chunk's subsequences share one prefix sum g over its
// samples (relative to its first, so g stays on the scale of the local
// variation).
long double subsequences_total(const std::vector<double>& v, std::size_t m, std::size_t count, unsigned threads) {
  constexpr std::size_t chunk = 1024;
  const std::size_t chunks = (count + chunk - 1) / chunk;
  const std::size_t L = 3 * m;
  std::vector<long double> part(chunks, 0.0L);
  const unsigned t = static_cast<unsigned>(std::min<std::size_t>(threads, chunks));
  detail::parallel_for(chunks, t, [&](std::size_t c) {
    // O(L) to allocate, against O(1024·L) of work in the chunk.
    std::vector<double> scratch(L + 1), prefix(chunk + L + 1);
    const std::size_t a = c * chunk, b = std::min(count, a + chunk);
    const double ref = v[a];
    double* g = prefix.data();
    g[0] = 0.0;
    for (std::size_t i = 0; i < b - a + L - 1; ++i) g[i + 1] = g[i] + (v[a + i] - ref);
    long double s = 0.0L;
    for (std::size_t n = a; n < b; ++n) s += subsequence_sum(g + (n - a), v[n] - ref, m, scratch.data());
    part[c] = s;
  });
  long double total = 0.0L;
  for (long double p : part) total += p;
  return total;
}

}  // namespace

namespace detail {

void totdev_of_padded(double* e, std::size_t n_phase, std::size_t pad, DeviationResult& r, unsigned threads_in) {
  const std::span<const std::size_t> m = r.m;
  for (std::size_t j = 1; j <= pad; ++j) {
    e[pad - j] = 2 * e[pad] - e[pad + j];
    e[pad + n_phase - 1 + j] = 2 * e[pad + n_phase - 1] - e[pad + n_phase - 1 - j];
  }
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
  const double* c = e + pad;
  parallel_for(chunks * chains, threads_for_terms(threads_in, terms * m.size()), [&](std::size_t job) {
    const std::size_t k = job / chains, j = job % chains;
    totvar_range(c, m.data() + first[j], first[j + 1] - first[j], 1 + k * chunk, 1 + std::min(terms, (k + 1) * chunk),
                 part.data() + k * m.size() + first[j]);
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
  const unsigned threads = threads_or_default(threads_in);
  DeviationResult r = detail::result_frame(stat, phase, m);
  if (m.empty()) return r;
  const std::vector<double>& s = phase.sums;
  switch (stat) {
    case Statistic::totdev: {
      // x* with a pad of the largest m on each side (eq. (25)'s reflections).
      const std::size_t pad = *std::max_element(m.begin(), m.end());
      const auto extended = std::make_unique_for_overwrite<double[]>(n_phase + 2 * pad);  // every entry set below
      std::copy(s.begin(), s.end(), extended.get() + pad);
      detail::totdev_of_padded(extended.get(), n_phase, pad, r, threads_in);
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
      for (std::size_t i = 0; i < m.size(); ++i) {
        const long double mm = static_cast<long double>(m[i]);
        const long double count = static_cast<long double>(r.n_terms[i]);
        long double var = 0.0L;
        if (stat == Statistic::htotdev && m[i] == 1) {  // Stable32: the overlapping HDEV at m = 1
          const std::size_t one[] = {1};
          r.deviation[i] = deviation(Statistic::ohdev, phase, one, {.threads = threads}).deviation[0];
          continue;
        }
        if (stat == Statistic::htotdev)
          var = subsequences_total(rate, m[i], r.n_terms[i], threads) / (36.0L * mm * mm * mm * count);
        else  // (m·z)² summed: /(m²·6m) per subsequence, /(2m²·M) over them (x = τ0·S, τ = m·τ0)
          var = subsequences_total(s, m[i], r.n_terms[i], threads) / (12.0L * mm * mm * mm * mm * mm * count);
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
