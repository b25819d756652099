#include "resotherm/analysis/theo1.hpp"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "resotherm/analysis/tau_grid.hpp"
#include "lane_sum.hpp"
#include "parallel_for.hpp"

namespace resotherm::analysis {
namespace {

// Σ_{i∈[i0,i1)} Σ_δ [(S_i − S_{i+h−δ}) + (S_{i+m} − S_{i+h+δ})]² / (h − δ), h = m/2.
RESOTHERM_SIMD_CLONES
long double theo1_range(const double* s, std::size_t m, std::size_t i0, std::size_t i1) {
  const std::size_t h = m / 2;
  long double total = 0.0L;
  const double* si = s + i0;
  for (std::size_t d = 0; d < h; ++d) {
    const double* a = si + h - d;  // x_{i+h−δ}
    const double* b = si + h + d;  // x_{i+h+δ}
    total += detail::lane_sum(i1 - i0, [=](std::size_t k) { return (si[k] - a[k]) + (si[k + m] - b[k]); }) /
             static_cast<long double>(h - d);
  }
  return total;
}

}  // namespace

DeviationResult theo1_deviation(const CentredPhase& phase, std::span<const std::size_t> m, unsigned threads_in) {
  const std::size_t n = phase.n_samples();
  const unsigned threads = threads_in ? threads_in : std::max(1u, std::thread::hardware_concurrency());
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
    const std::size_t count = n + 1 - m[k];  // values of i
    // Blocks of i: each reads S over [i0, i1 + m], kept in cache across δ.
    constexpr std::size_t block = 1024;
    const std::size_t blocks = (count + block - 1) / block;
    std::vector<long double> part(blocks, 0.0L);
    detail::parallel_for(blocks, static_cast<unsigned>(std::min<std::size_t>(threads, blocks)), [&](std::size_t b) {
      part[b] = theo1_range(phase.sums.data(), m[k], b * block, std::min(count, (b + 1) * block));
    });
    long double total = 0.0L;
    for (long double p : part) total += p;
    const long double mm = static_cast<long double>(m[k]);
    const long double var = total / (0.75L * static_cast<long double>(count) * mm * mm);
    r.deviation[k] = static_cast<double>(std::sqrt(std::max(var, 0.0L)));
  }
  return r;
}

}  // namespace resotherm::analysis
