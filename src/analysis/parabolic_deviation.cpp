#include "parabolic_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "parallel_for.hpp"

namespace resotherm::analysis::detail {
namespace {

// Σ W_i² for i in [i0, i1), W_i = Σ_{k<m} ((m−1)/2 − k)·d_{i+k}, d_j = S_j − S_{j+m}.
// With A_i = Σ_k d_{i+k} and B_i = Σ_k k·d_{i+k}: W_i = (m−1)/2·A_i − B_i,
// A_{i+1} = A_i − d_i + d_{i+m}, B_{i+1} = B_i + m·d_{i+m} − A_{i+1}: O(1) per
// term, slid in long double (B sums the rounding of A: a double drifts by
// ~i^1.5 ulp), seeded by the direct sums at the range start.
long double parabolic_sum(const double* s, std::size_t m, std::size_t i0, std::size_t i1) {
  if (i0 >= i1) return 0.0L;
  const auto d = [=](std::size_t j) { return static_cast<long double>(s[j]) - s[j + m]; };
  long double a = 0.0L, b = 0.0L;
  for (std::size_t k = 0; k < m; ++k) {
    const long double v = d(i0 + k);
    a += v;
    b += static_cast<long double>(k) * v;
  }
  const long double half = (static_cast<long double>(m) - 1.0L) / 2.0L;
  const long double mm = static_cast<long double>(m);
  long double total = 0.0L;
  for (std::size_t i = i0;; ++i) {
    const long double w = half * a - b;
    total += w * w;
    if (i + 1 >= i1) break;
    const long double in = d(i + m);
    a += in - d(i);
    b += mm * in - a;
  }
  return total;
}

}  // namespace

void parabolic_deviations(const CentredPhase& phase, DeviationResult& r, unsigned requested_threads) {
  const double* s = phase.sums.data();
  // Ranges of a fixed size for each m, at least 4m so the O(m) seed stays a
  // small part (m = 1: one range), for one set of threads over the whole
  // grid (a set per τ cost more than the sums for --taus all).
  std::size_t terms = 0;
  for (std::size_t n : r.n_terms) terms += n;
  const auto range = [&](std::size_t k) {
    return r.m[k] == 1 ? std::max<std::size_t>(1, r.n_terms[k]) : std::max<std::size_t>(std::size_t{1} << 16, 4 * r.m[k]);
  };
  const std::vector<long double> sums =
      sums_over_ranges(r.n_terms, range, threads_for_terms(requested_threads, terms),
                       [&](std::size_t k, std::size_t i0, std::size_t i1) {
                         const std::size_t m = r.m[k];
                         if (m > 1) return parabolic_sum(s, m, i0, i1);
                         long double sum = 0.0L;  // Allan variance, SP 1065 eq. (10)
                         for (std::size_t i = i0; i < i1; ++i) {
                           const long double v =
                               (static_cast<long double>(s[i + 2]) - s[i + 1]) - (static_cast<long double>(s[i + 1]) - s[i]);
                           sum += v * v;
                         }
                         return sum;
                       });
  for (std::size_t k = 0; k < r.m.size(); ++k) {
    const auto mm = static_cast<long double>(r.m[k]);
    const auto count = static_cast<long double>(r.n_terms[k]);
    const long double var =
        r.m[k] == 1 ? sums[k] / (2.0L * count) : 72.0L * sums[k] / (count * mm * mm * mm * mm * mm * mm);
    r.deviation[k] = static_cast<double>(std::sqrt(std::max(var, 0.0L)));
  }
}

}  // namespace resotherm::analysis::detail
