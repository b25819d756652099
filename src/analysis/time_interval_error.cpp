#include "resotherm/analysis/time_interval_error.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "parallel_for.hpp"
#include "resotherm/analysis/all_tau_sums.hpp"
#include "resotherm/analysis/tau_grid.hpp"
#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

unsigned thread_count(unsigned requested, std::size_t n) {
  const unsigned t = requested ? requested : detail::threads_for_samples(n);
  return std::max(1u, t);
}

// Ranges [lo, hi) of n items split over t parts.
std::size_t part_begin(std::size_t n, unsigned t, unsigned parts) { return n * t / parts; }

// max over i < n of (max(hi[i], hi[i+s]) − min(lo[i], lo[i+s])): the MTIE
// over windows covered by two level blocks s apart.
// Eight independent maxima, so the loop vectorises without reassociating
// anything (a max is exact in any order).
double widest(const double* hi, const double* lo, std::size_t s, std::size_t i0, std::size_t i1) {
  constexpr std::size_t lanes = 8;
  double best[lanes] = {};
  std::size_t i = i0;
  for (; i + lanes <= i1; i += lanes)
    for (std::size_t l = 0; l < lanes; ++l) {
      const double a = hi[i + l] > hi[i + l + s] ? hi[i + l] : hi[i + l + s];
      const double b = lo[i + l] < lo[i + l + s] ? lo[i + l] : lo[i + l + s];
      const double d = a - b;
      best[l] = d > best[l] ? d : best[l];
    }
  for (; i < i1; ++i) {
    const double a = std::max(hi[i], hi[i + s]);
    const double b = std::min(lo[i], lo[i + s]);
    best[0] = std::max(best[0], a - b);
  }
  return *std::max_element(best, best + lanes);
}

// `order`: the τ by ascending m. threads: per τ (a long record); requested:
// the caller's request (0: default), for the τ that share a level.
void mtie_all(std::span<const double> x, std::span<const std::size_t> m, std::span<std::size_t> order,
              std::vector<double>& out, unsigned threads, unsigned requested) {
  const std::size_t np = x.size();
  std::vector<double> hi(x.begin(), x.end()), lo(x.begin(), x.end());
  std::size_t level = 1;  // hi[i] = max(x[i..i+level)), i < np − level + 1
  for (std::size_t pos = 0; pos < order.size();) {
    const std::size_t len = m[order[pos]] + 1;  // points per window
    while (level * 2 <= len) {                   // next level, in place (ascending i reads the old hi[i + level])
      const std::size_t valid = np - 2 * level + 1;
      for (std::size_t i = 0; i < valid; ++i) {
        hi[i] = std::max(hi[i], hi[i + level]);
        lo[i] = std::min(lo[i], lo[i + level]);
      }
      level *= 2;
    }
    // The τ that need no further level (--taus all: up to thousands) read
    // hi and lo only: given to the threads together when they are worth it
    // (one short record's τ one by one would run on one core). A max is
    // exact in any order: the same result either way.
    std::size_t end = pos, windows_in_group = 0;
    for (; end < order.size() && level * 2 > m[order[end]] + 1; ++end) windows_in_group += np - m[order[end]];
    const unsigned group_threads = detail::threads_for_terms(requested, windows_in_group);
    if (end - pos > 1 && group_threads > 1) {
      detail::parallel_for(end - pos, group_threads, [&](std::size_t j) {
        const std::size_t idx = order[pos + j], l = m[idx] + 1;
        out[idx] = widest(hi.data(), lo.data(), l - level, 0, np - l + 1);
      });
      pos = end;
      continue;
    }
    for (; pos < end; ++pos) {
      const std::size_t idx = order[pos], l = m[idx] + 1;
      const std::size_t windows = np - l + 1;
      std::vector<double> part(threads, 0.0);
      detail::parallel_for(threads, threads, [&](std::size_t t) {
        part[t] = widest(hi.data(), lo.data(), l - level, part_begin(windows, static_cast<unsigned>(t), threads),
                         part_begin(windows, static_cast<unsigned>(t) + 1, threads));
      });
      out[idx] = *std::max_element(part.begin(), part.end());
    }
  }
}

// Σ (x[i+m] − x[i])², i < n, in four double lanes per block of 2048,
// blocks summed in long double.
long double tie_sum(const double* x, std::size_t m, std::size_t i0, std::size_t i1) {
  long double total = 0.0L;
  constexpr std::size_t block = 2048;
  for (std::size_t b0 = i0; b0 < i1; b0 += block) {
    const std::size_t b1 = std::min(i1, b0 + block);
    double lane[4] = {0, 0, 0, 0};
    std::size_t i = b0;
    for (; i + 4 <= b1; i += 4)
      for (std::size_t l = 0; l < 4; ++l) {
        const double d = x[i + l + m] - x[i + l];
        lane[l] += d * d;
      }
    for (; i < b1; ++i) {
      const double d = x[i + m] - x[i];
      lane[0] += d * d;
    }
    total += (static_cast<long double>(lane[0]) + lane[1]) + (static_cast<long double>(lane[2]) + lane[3]);
  }
  return total;
}

}  // namespace

std::vector<double> phase_of(const CentredPhase& p) {
  std::vector<double> x(p.sums.size());
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = static_cast<double>(static_cast<long double>(p.tau0_s) *
                               (static_cast<long double>(p.sums[k]) + static_cast<long double>(k) * p.mean));
  return x;
}

namespace {

// Σ_{i<N+1−m} (x_{i+m} − x_i)² for every m ≤ m_max by FFT (see the header),
// NaN where the rounding bound is not small against the sum.
std::vector<long double> fast_tie_sums(std::span<const double> x, std::size_t m_max) {
  const std::size_t np = x.size(), n = np - 1;
  const long double slope = (static_cast<long double>(x[n]) - x[0]) / static_cast<long double>(n);
  std::vector<double> z(np);
  std::vector<long double> prefix(np + 1, 0.0L);
  long double mean = 0.0L;
  for (std::size_t k = 0; k < np; ++k) {
    z[k] = static_cast<double>((static_cast<long double>(x[k]) - x[0]) - slope * static_cast<long double>(k));
    prefix[k + 1] = prefix[k] + z[k];
    mean += z[k];
  }
  mean /= static_cast<long double>(np);
  long double energy = 0.0L;
  std::vector<double> zc(np);
  for (std::size_t k = 0; k < np; ++k) {
    zc[k] = static_cast<double>(z[k] - mean);
    energy += static_cast<long double>(zc[k]) * zc[k];
  }
  static constexpr double first[] = {-1.0, 1.0};
  const std::vector<double> q = all_tau_difference_sums(zc, first, m_max);
  const long double bound = 8e-16L * std::log2(static_cast<long double>(np)) * energy;
  std::vector<long double> out(m_max + 1, std::numeric_limits<long double>::quiet_NaN());
  for (std::size_t m = 1; m <= m_max; ++m) {
    if (!(q[m] > 0) || bound > 1e-11L * q[m]) continue;
    // x_{i+m} − x_i = Δz_i + m·slope: Σ Δz² + 2m·slope·Σ Δz + terms·(m·slope)².
    const std::size_t terms = np - m;
    const long double dz = (prefix[terms + m] - prefix[m]) - (prefix[terms] - prefix[0]);
    const long double ms = static_cast<long double>(m) * slope;
    out[m] = q[m] + 2.0L * ms * dz + static_cast<long double>(terms) * ms * ms;
  }
  return out;
}

}  // namespace

DeviationResult time_interval_error(Statistic stat, std::span<const double> x, double tau0_s,
                                    std::span<const std::size_t> m, const TimeIntervalOptions& options) {
  const unsigned threads = options.threads;
  if (!is_time_interval_error(stat))
    throw RequestError(fmt::format("time_interval_error: statistic {} is not mtie or tierms", name(stat)));
  if (x.size() < 2) throw DataError("time_interval_error: fewer than 2 phase points");
  const std::size_t n = x.size() - 1;  // rate samples
  for (std::size_t v : m)
    if (v < 1 || v > n)
      throw DataError(
          fmt::format("averaging factor {} outside 1..{} for {} of {} phase points", v, n, name(stat), x.size()));
  DeviationResult r;
  r.statistic = stat;
  r.tau0_s = tau0_s;
  r.m.assign(m.begin(), m.end());
  r.deviation.assign(m.size(), 0.0);
  for (std::size_t v : m) {
    r.tau_s.push_back(static_cast<double>(v) * tau0_s);
    r.n_terms.push_back(n_terms(stat, n, v));
  }
  const unsigned t = thread_count(threads, x.size());
  std::vector<std::size_t> order(m.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return m[a] < m[b]; });
  if (stat == Statistic::mtie) {
    mtie_all(x, m, order, r.deviation, t, threads);
    return r;
  }
  std::vector<long double> fast;
  if (m.size() > options.fast_above_count && !m.empty()) {
    const std::size_t m_max = *std::max_element(m.begin(), m.end());
    if (m_max >= options.fft_from_m) fast = fast_tie_sums(x, m_max);
  }
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::size_t terms = r.n_terms[i];
    if (!fast.empty() && m[i] >= options.fft_from_m && !std::isnan(fast[m[i]])) {
      r.deviation[i] = static_cast<double>(std::sqrt(std::max(fast[m[i]], 0.0L) / static_cast<long double>(terms)));
      continue;
    }
    std::vector<long double> part(t, 0.0L);
    detail::parallel_for(t, t, [&](std::size_t k) {
      part[k] = tie_sum(x.data(), m[i], part_begin(terms, static_cast<unsigned>(k), t),
                        part_begin(terms, static_cast<unsigned>(k) + 1, t));
    });
    long double sum = 0.0L;
    for (long double v : part) sum += v;
    r.deviation[i] = static_cast<double>(std::sqrt(sum / static_cast<long double>(terms)));
  }
  return r;
}

}  // namespace resotherm::analysis
