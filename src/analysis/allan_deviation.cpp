#include "resotherm/analysis/allan_deviation.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "resotherm/analysis/all_tau_sums.hpp"
#include "resotherm/analysis/time_interval_error.hpp"
#include "parabolic_deviation.hpp"
#include "resotherm/analysis/theo1.hpp"
#include "resotherm/analysis/total_deviation.hpp"
#include "resotherm/error.hpp"
#include "lane_sum.hpp"
#include "parallel_for.hpp"
#include "phase_sums.hpp"
#include "result_frame.hpp"
#include "totdev_of_sums.hpp"

namespace resotherm::analysis {
namespace {

using detail::lane_sum;

// Per averaging factor: the running total.
struct TauSum {
  std::size_t m = 0;
  std::size_t n = 0;  // terms
  long double sum = 0.0L;
};

// P[k] = Σ_{i<k} S[i] as a double-double hi + lo (TwoSum at every step, so
// hi + lo holds P to ~1e-30 relative): mdev's inner sum of m second
// differences is then P's third difference at lag m, O(1) per term and
// vectorisable. Each hi difference is rounded relative to itself (the lo
// parts carry what hi dropped), so a term keeps the digits of the direct sum.
struct PrefixSums {
  std::vector<double> hi, lo;
};

// Kept per thread from one call to the next up to 2^21 samples (32 MiB): a
// fresh pair of vectors costs page faults and a memset, at 10^5 samples a
// third of an mdev call at decade τ (Python calls repeatedly); beyond that
// it is freed after the call.
constexpr std::size_t kept_prefix_samples = std::size_t{1} << 21;

PrefixSums& prefix_storage() {
  static thread_local PrefixSums storage;
  return storage;
}

void release_prefix_storage() {
  PrefixSums& p = prefix_storage();
  if (p.hi.size() > kept_prefix_samples) p = PrefixSums{};
}

// P of the size values s(0..size): S itself, or S formed on the fly.
template <class Sums>
const PrefixSums& prefix_sums(std::size_t size, Sums s) {
  PrefixSums& p = prefix_storage();
  p.hi.resize(size + 1);  // no memset when the size is the last call's
  p.lo.resize(size + 1);
  double hi = 0.0, lo = 0.0;
  p.hi[0] = p.lo[0] = 0.0;
  for (std::size_t k = 0; k < size; ++k) {
    const double v = s(k);
    const double t = hi + v;
    const double b = t - hi;
    lo += (hi - (t - b)) + (v - b);  // TwoSum's rounding error of hi + v
    hi = t;
    p.hi[k + 1] = hi;
    p.lo[k + 1] = lo;
  }
  return p;
}

// Second difference of S at i, lag m (NIST SP 1065 eq. (10)'s numerator).
inline double second_diff(const double* s, std::size_t i, std::size_t m) {
  return (s[i + 2 * m] - s[i + m]) - (s[i + m] - s[i]);
}

// Third difference (eq. (18)'s numerator).
inline double third_diff(const double* s, std::size_t i, std::size_t m) {
  return (s[i + 3 * m] - s[i]) - 3.0 * (s[i + 2 * m] - s[i + m]);
}

// eq. (14): Σ_{i=j}^{j+m−1} d_i = P[j+3m] − 3P[j+2m] + 3P[j+m] − P[j], P = h + l.
inline double mdev_term(const double* h, const double* l, std::size_t i, std::size_t m) {
  const double outer = (h[i + 3 * m] - h[i]) + (l[i + 3 * m] - l[i]);
  const double inner = (h[i + 2 * m] - h[i + m]) + (l[i + 2 * m] - l[i + m]);
  return outer - 3.0 * inner;
}

constexpr std::size_t block = 2048;

#ifdef RESOTHERM_AVX512_KERNELS
using detail::double8;
using detail::load8;

// Doubling chains of factors m_0, 2m_0, 4m_0, … (octave grids; the 1, 2, 4
// of each decade): the point at lag 2m_k of one sum is the point at lag
// m_{k+1} of the next, so a chain loads it once for both (the loads, not
// the arithmetic, bound these loops). o[k] = m_k, o[G] = 2m_{G−1}. Each
// term is the expression of overlapping_range's single sums, term for term.
struct OadevChain {  // eq. (10)
  const double* b;
  const std::size_t* o;
  struct State {
    double8 v0, p, f;  // x[i], x[i+m_k], x[i+m_k] − x[i]
  };
  [[gnu::always_inline]] RESOTHERM_AVX512 State start(std::size_t i) const {
    const double8 v0 = load8(b + i), p = load8(b + o[0] + i);
    return {v0, p, p - v0};
  }
  [[gnu::always_inline]] RESOTHERM_AVX512 double8 next(State& s, int k, std::size_t i) const {
    const double8 q = load8(b + o[k + 1] + i);
    const double8 d = (q - s.p) - s.f;
    s.p = q;
    s.f = q - s.v0;
    return d;
  }
  double term(int k, std::size_t i) const { return second_diff(b, i, o[k]); }
};

struct OhdevChain {  // eq. (18)
  const double* b;
  const std::size_t* o;
  struct State {
    double8 v0, p;
  };
  [[gnu::always_inline]] RESOTHERM_AVX512 State start(std::size_t i) const { return {load8(b + i), load8(b + o[0] + i)}; }
  [[gnu::always_inline]] RESOTHERM_AVX512 double8 next(State& s, int k, std::size_t i) const {
    const double8 q = load8(b + o[k + 1] + i), r = load8(b + 3 * o[k] + i);
    const double8 d = (r - s.v0) - 3.0 * (q - s.p);
    s.p = q;
    return d;
  }
  double term(int k, std::size_t i) const { return third_diff(b, i, o[k]); }
};

struct MdevChain {  // eq. (14) from the prefix sums P = h + l
  const double* h;
  const double* l;
  const std::size_t* o;
  struct State {
    double8 h0, l0, hp, lp;
  };
  [[gnu::always_inline]] RESOTHERM_AVX512 State start(std::size_t i) const {
    return {load8(h + i), load8(l + i), load8(h + o[0] + i), load8(l + o[0] + i)};
  }
  [[gnu::always_inline]] RESOTHERM_AVX512 double8 next(State& s, int k, std::size_t i) const {
    const double8 hq = load8(h + o[k + 1] + i), lq = load8(l + o[k + 1] + i);
    const double8 hr = load8(h + 3 * o[k] + i), lr = load8(l + 3 * o[k] + i);
    const double8 d = ((hr - s.h0) + (lr - s.l0)) - 3.0 * ((hq - s.hp) + (lq - s.lp));
    s.hp = hq;
    s.lp = lq;
    return d;
  }
  double term(int k, std::size_t i) const { return mdev_term(h, l, i, o[k]); }
};

template <int G>
RESOTHERM_AVX512 void chain_sums(Statistic stat, const double* s, const PrefixSums* p, std::size_t b0,
                                 std::size_t len, const std::size_t* o, long double* out) {
  if (stat == Statistic::oadev)
    detail::chain_lane_sums<G>(len, OadevChain{s + b0, o}, out);
  else if (stat == Statistic::ohdev)
    detail::chain_lane_sums<G>(len, OhdevChain{s + b0, o}, out);
  else
    detail::chain_lane_sums<G>(len, MdevChain{p->hi.data() + b0, p->lo.data() + b0, o}, out);
}

constexpr std::size_t longest_chain = 4;  // 16 lanes × 4 sums: the AVX-512 registers hold them

// The chain of sums taus[k..] that overlapping_range can do together over
// the full block ending at b1: 1 if none (or no AVX-512).
std::size_t chain_length(Statistic stat, std::span<const TauSum> taus, std::size_t k, std::size_t b1) {
  const bool chained = stat == Statistic::oadev || stat == Statistic::ohdev || stat == Statistic::mdev ||
                       stat == Statistic::tdev;
  if (!chained || !detail::has_avx512() || taus[k].n < b1) return 1;
  std::size_t g = 1;
  while (g < longest_chain && k + g < taus.size() && taus[k + g].m == 2 * taus[k + g - 1].m && taus[k + g].n >= b1)
    ++g;
  return g;
}
#endif

// Terms j in [j0, j1) of every factor in `taus`, block by block: within a
// block all factors read the same few stretches of S, which then come from
// cache; one pass over memory serves every τ of an octave grid.
// Built for AVX-512F, AVX2 and baseline, chosen at run time, the same bits
// on each (lane_sum.hpp); 10^7 samples, 22 octave τ: 47–50 → 37–40 ms in
// `adev` from the AVX2 clone alone (2026-12-15).
RESOTHERM_SIMD_CLONES
void overlapping_range(Statistic stat, const double* s, const PrefixSums* p, std::span<TauSum> taus,
                       std::size_t j0, std::size_t j1) {
  for (std::size_t b0 = j0; b0 < j1; b0 += block) {
    const std::size_t b1 = std::min(b0 + block, j1);
    for (std::size_t k = 0; k < taus.size();) {
#ifdef RESOTHERM_AVX512_KERNELS
      if (const std::size_t g = chain_length(stat, taus, k, b1); g > 1) {
        std::size_t o[longest_chain + 1];
        long double sum[longest_chain] = {};
        for (std::size_t c = 0; c < g; ++c) o[c] = taus[k + c].m;
        o[g] = 2 * taus[k + g - 1].m;
        if (g == 2) chain_sums<2>(stat, s, p, b0, b1 - b0, o, sum);
        else if (g == 3) chain_sums<3>(stat, s, p, b0, b1 - b0, o, sum);
        else chain_sums<4>(stat, s, p, b0, b1 - b0, o, sum);
        for (std::size_t c = 0; c < g; ++c) taus[k + c].sum += sum[c];
        k += g;
        continue;
      }
#endif
      TauSum& t = taus[k++];
      const std::size_t e = std::min(b1, t.n);
      if (b0 >= e) continue;
      const std::size_t m = t.m;
      const double* base = s + b0;
      switch (stat) {
        case Statistic::oadev: t.sum += lane_sum(e - b0, [=](std::size_t i) { return second_diff(base, i, m); }); break;
        case Statistic::ohdev: t.sum += lane_sum(e - b0, [=](std::size_t i) { return third_diff(base, i, m); }); break;
        case Statistic::mdev:
        case Statistic::tdev: {
          const double* h = p->hi.data() + b0;
          const double* l = p->lo.data() + b0;
          t.sum += lane_sum(e - b0, [=](std::size_t i) { return mdev_term(h, l, i, m); });
          break;
        }
        case Statistic::adev:
        case Statistic::hdev: break;  // not overlapping: see below
        case Statistic::pdev:
        case Statistic::mtie:
        case Statistic::tierms:
        case Statistic::gradev: break;  // own files (gradev: oadev's, see deviation())
        case Statistic::totdev:
        case Statistic::mtotdev:
        case Statistic::ttotdev:
        case Statistic::htotdev:
        case Statistic::theo1: break;  // total_deviation.cpp, theo1.cpp
      }
    }
  }
}

// Σ (S[i+2m] − 2S[i+m] + S[i])², i = 0, m, 2m, … (eq. (6)), or for hdev the
// third differences (eq. (17)), over the terms k0 .. k0 + len − 1 (one block).
// Stride = m when m is not known at compile time (0); m = 1, 2, 4, 8 are built
// with theirs, so the loads vectorise (contiguous, or permuted from
// contiguous vectors instead of one load per point): the same terms in the
// same lanes, the same bits.
template <std::size_t Stride>
RESOTHERM_SIMD_CLONES long double strided_block(Statistic stat, const double* s, std::size_t m_run, std::size_t k0,
                                                std::size_t len) {
  const std::size_t m = Stride ? Stride : m_run;
  const double* b0 = s + k0 * m;
  if (stat == Statistic::hdev) return lane_sum(len, [=](std::size_t k) { return third_diff(b0, k * m, m); });
  return lane_sum(len, [=](std::size_t k) { return second_diff(b0, k * m, m); });
}

long double non_overlapping_block(Statistic stat, const double* s, std::size_t m, std::size_t k0, std::size_t len) {
  switch (m) {
    case 1: return strided_block<1>(stat, s, m, k0, len);
    case 2: return strided_block<2>(stat, s, m, k0, len);
    case 4: return strided_block<4>(stat, s, m, k0, len);
    case 8: return strided_block<8>(stat, s, m, k0, len);
    default: return strided_block<0>(stat, s, m, k0, len);
  }
}

// The whole sum at m: N/m terms, cheap.
long double non_overlapping_sum(Statistic stat, const double* s, std::size_t m, std::size_t n) {
  long double total = 0.0L;
  for (std::size_t k0 = 0; k0 < n; k0 += block) total += non_overlapping_block(stat, s, m, k0, std::min(block, n - k0));
  return total;
}

// The sums of several small factors in one pass over S: their blocks taken
// in the order of the point each starts at, so a stretch of S read from
// memory for one factor's block is in cache for the others' (at m ≤ 8 each
// factor reads every cache line; alone, each was a pass over S). A block
// spans block·m points, 8 doubles at m = 32: 512 KiB, within L2. Each
// factor's blocks are still added in order: the same bits as alone.
constexpr std::size_t interleaved_max_m = 32;

void interleaved_non_overlapping_sums(Statistic stat, const double* s, std::span<const std::size_t> m,
                                      std::span<const std::size_t> n_terms, long double* totals) {
  std::vector<std::size_t> next(m.size(), 0);  // each factor's next block's first term
  for (;;) {
    std::size_t pick = m.size(), start = 0;
    for (std::size_t j = 0; j < m.size(); ++j)
      if (next[j] < n_terms[j] && (pick == m.size() || next[j] * m[j] < start)) {
        pick = j;
        start = next[j] * m[j];
      }
    if (pick == m.size()) return;
    const std::size_t len = std::min(block, n_terms[pick] - next[pick]);
    totals[pick] += non_overlapping_block(stat, s, m[pick], next[pick], len);
    next[pick] += len;
  }
}

// σ from the sum of squares at m (formulas in allan_deviation.hpp).
double deviation_at(Statistic stat, std::size_t n_samples, double tau0_s, std::size_t m, long double sum) {
  const long double n = static_cast<long double>(n_terms(stat, n_samples, m));
  const long double mm = static_cast<long double>(m);
  long double var = 0.0L;
  switch (stat) {
    case Statistic::adev:
    case Statistic::oadev: var = sum / (2.0L * mm * mm * n); break;
    case Statistic::hdev:
    case Statistic::ohdev: var = sum / (6.0L * mm * mm * n); break;
    case Statistic::mdev:
    case Statistic::tdev: var = sum / (2.0L * mm * mm * mm * mm * n); break;
    case Statistic::pdev:
    case Statistic::mtie:
    case Statistic::tierms:
    case Statistic::gradev: break;  // not from these sums
    case Statistic::totdev:
    case Statistic::mtotdev:
    case Statistic::ttotdev:
    case Statistic::htotdev:
    case Statistic::theo1: break;  // not reached: total_deviation.cpp, theo1.cpp
  }
  double sigma = static_cast<double>(std::sqrt(std::max(var, 0.0L)));
  if (stat == Statistic::tdev) sigma *= static_cast<double>(m) * tau0_s / std::sqrt(3.0);  // eq. (15)
  return sigma;
}

unsigned thread_count(const DeviationOptions& o, std::size_t jobs) {
  return static_cast<unsigned>(std::min<std::size_t>(detail::default_threads(o.threads), std::max<std::size_t>(jobs, 1)));
}

using detail::parallel_for;

// r.deviation[i] for i in `direct` from the direct sums over sp[0..n]
// (mdev, tdev: over prefix), each sum times `scale` (phase data: 1/τ0²).
void direct_deviations(Statistic stat, const double* sp, const PrefixSums* prefix, std::size_t n, long double scale,
                       std::span<const std::size_t> m, std::span<const std::size_t> direct, DeviationResult& r,
                       const DeviationOptions& options) {
  std::size_t terms = 0;
  for (std::size_t i : direct) terms += r.n_terms[i];
  DeviationOptions sized = options;
  sized.threads = detail::threads_for_terms(options.threads, terms);
  const unsigned threads = thread_count(sized, n / block + 1);
  if (stat == Statistic::adev || stat == Statistic::hdev) {
    std::vector<std::size_t> small, small_m, small_n, large;
    for (std::size_t i : direct) {
      (m[i] <= interleaved_max_m ? small : large).push_back(i);
      if (m[i] <= interleaved_max_m) {
        small_m.push_back(m[i]);
        small_n.push_back(r.n_terms[i]);
      }
    }
    std::vector<long double> totals(small.size(), 0.0L);
    interleaved_non_overlapping_sums(stat, sp, small_m, small_n, totals.data());
    for (std::size_t k = 0; k < small.size(); ++k)
      r.deviation[small[k]] = deviation_at(stat, n, r.tau0_s, small_m[k], scale * totals[k]);
    parallel_for(large.size(), threads, [&](std::size_t k) {
      const std::size_t i = large[k];
      r.deviation[i] = deviation_at(stat, n, r.tau0_s, m[i], scale * non_overlapping_sum(stat, sp, m[i], r.n_terms[i]));
    });
    return;
  }
  // Groups of τ, each over fixed chunks of terms: the jobs (group, chunk) of
  // all groups taken by one set of threads, the chunks added in order per
  // τ: the same bits for any thread count (and one set of threads for
  // --taus all, not one per group).
  constexpr std::size_t group = 24;
  constexpr std::size_t chunk = 16 * block;
  struct Job {
    std::size_t g0, g1, longest, c;
    std::vector<TauSum> sums;
  };
  std::vector<Job> jobs;
  for (std::size_t g0 = 0; g0 < direct.size(); g0 += group) {
    const std::size_t g1 = std::min(direct.size(), g0 + group);
    std::size_t longest = 0;
    for (std::size_t k = g0; k < g1; ++k) longest = std::max(longest, r.n_terms[direct[k]]);
    for (std::size_t c = 0; c * chunk < longest; ++c) {
      Job job{g0, g1, longest, c, {}};
      for (std::size_t k = g0; k < g1; ++k) job.sums.push_back({m[direct[k]], r.n_terms[direct[k]]});
      jobs.push_back(std::move(job));
    }
  }
  parallel_for(jobs.size(), threads, [&](std::size_t j) {
    Job& job = jobs[j];
    overlapping_range(stat, sp, prefix, job.sums, job.c * chunk, std::min(job.longest, (job.c + 1) * chunk));
  });
  for (std::size_t j0 = 0; j0 < jobs.size();) {  // a group's jobs are consecutive, in chunk order
    std::size_t j1 = j0;
    while (j1 < jobs.size() && jobs[j1].g0 == jobs[j0].g0) ++j1;
    for (std::size_t k = jobs[j0].g0; k < jobs[j0].g1; ++k) {
      long double sum = 0.0L;
      for (std::size_t j = j0; j < j1; ++j) sum += jobs[j].sums[k - jobs[j0].g0].sum;
      r.deviation[direct[k]] = deviation_at(stat, n, r.tau0_s, m[direct[k]], scale * sum);
    }
    j0 = j1;
  }
}

void check_factors(Statistic stat, std::size_t n, std::span<const std::size_t> m, Reach reach) {
  const std::size_t m_top = max_averaging_factor(stat, n, reach);
  for (std::size_t v : m)
    if (v < 1 || v > m_top || n_terms(stat, n, v, reach) == 0)  // (theo1: m even, ≥ 10 or 2)
      throw DataError(fmt::format("averaging factor {} outside 1..{} for {} of {} samples", v, m_top, name(stat), n));
}

bool uses_fft(Statistic stat, std::span<const std::size_t> m, const DeviationOptions& options) {
  return (stat == Statistic::oadev || stat == Statistic::ohdev) && m.size() > options.fast_above_count &&
         !m.empty() && *std::max_element(m.begin(), m.end()) >= options.fft_from_m;
}

}  // namespace

DeviationResult phase_deviation(Statistic stat, std::span<const double> x, double tau0_s,
                                std::span<const std::size_t> m, const DeviationOptions& options) {
  if (!(tau0_s > 0.0)) throw DataError("sample interval tau0 must be > 0 s");
  if (x.size() < 2) throw DataError("phase data needs at least 2 points");
  const std::size_t n = x.size() - 1;
  check_factors(stat, n, m, options.reach);
  const Statistic as = stat == Statistic::gradev ? Statistic::oadev : stat;  // without gaps: oadev's terms
  if (stat == Statistic::totdev) {  // S formed in storage kept per thread, as centred_phase_of_phase would
    static thread_local std::vector<double> sums;
    sums.resize(x.size());
    DeviationResult r = detail::result_frame(stat, n, tau0_s, m, options.reach);
    detail::phase_sums(x, tau0_s, sums.data());
    detail::totdev_of_sums(sums.data(), x.size(), r, options.threads);
    if (sums.size() > kept_prefix_samples) sums = {};
    return r;
  }
  const bool of_x = as == Statistic::adev || as == Statistic::hdev || as == Statistic::oadev ||
                    as == Statistic::ohdev || as == Statistic::mdev || as == Statistic::tdev;
  if (!of_x || uses_fft(as, m, options)) {
    // S's storage kept per thread between calls, as the prefix sums' (the
    // page faults of a fresh 8(N + 1) bytes are a pass's worth).
    static thread_local std::vector<double> kept;
    CentredPhase p = centred_phase_of_phase(x, tau0_s, std::move(kept));
    DeviationResult r = deviation(stat, p, m, options);
    if (p.sums.size() <= kept_prefix_samples) kept = std::move(p.sums);
    return r;
  }
  DeviationResult r = detail::result_frame(as, n, tau0_s, m);
  std::vector<std::size_t> all(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) all[i] = i;
  if (as == Statistic::mdev || as == Statistic::tdev) {
    // P of centred_phase_of_phase's S, formed here term by term: the same bits, no S stored.
    const detail::PhaseSum s(x, tau0_s);
    const PrefixSums& p = prefix_sums(n + 1, [&](std::size_t k) { return s(x[k], static_cast<double>(k)); });
    direct_deviations(as, nullptr, &p, n, 1.0L, m, all, r, options);
    release_prefix_storage();
  } else {
    const long double rate_hz = 1.0L / static_cast<long double>(tau0_s);  // S = x/τ0: sums × 1/τ0²
    direct_deviations(as, x.data(), nullptr, n, rate_hz * rate_hz, m, all, r, options);
  }
  r.statistic = stat;
  return r;
}

DeviationResult deviation(Statistic stat, const CentredPhase& phase, std::span<const std::size_t> m,
                          const DeviationOptions& options) {
  const std::size_t n = phase.n_samples();
  check_factors(stat, n, m, options.reach);
  if (stat == Statistic::gradev) {  // without gaps: oadev's terms, one by one
    DeviationResult r = deviation(Statistic::oadev, phase, m, options);
    r.statistic = Statistic::gradev;
    return r;
  }
  if (is_total(stat) || stat == Statistic::theo1) {
    // Their sums do not depend on the reach; their term counts do.
    DeviationResult r = is_total(stat) ? total_deviation(stat, phase, m, options.threads)
                                       : theo1_deviation(phase, m, options.threads);
    for (std::size_t i = 0; i < m.size(); ++i) r.n_terms[i] = n_terms(stat, n, m[i], options.reach);
    return r;
  }
  DeviationResult r = detail::result_frame(stat, phase, m);

  if (stat == Statistic::pdev) {
    detail::parabolic_deviations(phase, r, options.threads);
    return r;
  }
  if (is_time_interval_error(stat)) {
    const std::vector<double> x = phase_of(phase);
    return time_interval_error(stat, x, phase.tau0_s, m,
                               {.threads = options.threads, .fast_above_count = options.fast_above_count,
                                .fft_from_m = options.fft_from_m});
  }

  // Many factors of oadev or ohdev: FFT lag products for the large ones.
  std::vector<double> fast;
  const bool use_fast = uses_fft(stat, m, options);
  if (use_fast) {
    const std::size_t m_max = *std::max_element(m.begin(), m.end());
    // Differences ignore a constant: remove the sums' mean to shrink the products.
    long double mean = 0.0L;
    for (double v : phase.sums) mean += v;
    mean /= static_cast<long double>(phase.sums.size());
    std::vector<double> a(phase.sums.size());
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<double>(phase.sums[i] - mean);
    static constexpr double second[] = {1.0, -2.0, 1.0};
    static constexpr double third[] = {-1.0, 3.0, -3.0, 1.0};
    fast = stat == Statistic::oadev ? all_tau_difference_sums(a, second, m_max)
                                    : all_tau_difference_sums(a, third, m_max);
  }
  // The factors left to the direct sums, in groups small enough that the
  // stretches of S one block touches stay in cache.
  std::vector<std::size_t> direct;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (use_fast && m[i] >= options.fft_from_m)
      r.deviation[i] = deviation_at(stat, n, phase.tau0_s, m[i], static_cast<long double>(fast[m[i]]));
    else
      direct.push_back(i);
  }
  const PrefixSums* prefix = nullptr;
  if ((stat == Statistic::mdev || stat == Statistic::tdev) && !direct.empty())
    prefix = &prefix_sums(phase.sums.size(), [&](std::size_t k) { return phase.sums[k]; });
  direct_deviations(stat, phase.sums.data(), prefix, n, 1.0L, m, direct, r, options);
  if (prefix) release_prefix_storage();
  return r;
}

DeviationResult deviation(Statistic stat, std::span<const double> y, double tau0_s, const TauSpec& taus,
                          const DeviationOptions& options) {
  const CentredPhase phase = centred_phase(y, tau0_s);
  const std::vector<std::size_t> m = averaging_factors(taus, stat, phase.n_samples(), tau0_s);
  return deviation(stat, phase, m, options);
}

}  // namespace resotherm::analysis
