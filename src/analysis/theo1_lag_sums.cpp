#include "theo1_lag_sums.hpp"

#include <algorithm>
#include <cmath>

#include "double_double.hpp"
#include "parallel_for.hpp"
#include "target_clones.hpp"

namespace resotherm::analysis::detail {
namespace {

// Prefix sums P(u) = Σ_{v<u} s_v·s_{v+L}, u = 0..n_products, as his and los.
struct Prefix {
  std::vector<double> hi, lo;
  Dd operator()(std::size_t u) const { return {hi[u], lo[u]}; }
  // Q(α, L) of the header: the sum over i < count from α.
  Dd over(std::size_t alpha, std::size_t count) const { return (*this)(alpha + count) - (*this)(alpha); }
};

// P_L for the lags lag0 .. lag0 + g − 1 (g ≤ 4) in one pass: four chains
// of adds, so their latencies overlap. s holds n_phase points and 4 zeros.
// (The clones inline std::fma: RESOTHERM_FMA_CLONES.)
RESOTHERM_FMA_CLONES
void prefix_products(const double* s, std::size_t n_phase, std::size_t lag0, std::size_t g, Prefix* p) {
  double hi[4] = {}, lo[4] = {};
  const std::size_t n = n_phase - lag0;  // products of the shortest lag; the others' extra ones read the zeros
  for (std::size_t k = 0; k < g; ++k) p[k].hi[0] = p[k].lo[0] = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    const double a = s[v];
    for (std::size_t k = 0; k < 4; ++k) {
      const double b = s[v + lag0 + k], q = a * b;
      add_to(hi[k], lo[k], q, std::fma(a, b, -q));
    }
    for (std::size_t k = 0; k < g; ++k) {
      p[k].hi[v + 1] = hi[k];
      p[k].lo[v + 1] = lo[k];
    }
  }
}

// What lag L adds to a[k] for the ascending factors f[k], k ∈ [from, f.size())
// (each ≥ L; top = N): the terms of the header's expansion at that lag.
RESOTHERM_FMA_CLONES
void add_lag_terms(const Prefix& pl, const Prefix& squares, std::size_t lag, std::size_t top,
                   std::span<const std::size_t> f, std::size_t from, const Dd* inv, const Dd* harmonic, Dd* a) {
  const Dd tail = pl(top + 1 - lag);
  for (std::size_t k = from; k < f.size(); ++k) {
    const std::size_t mm = f[k], h = mm / 2, count = top + 1 - mm;
    if (mm == lag) {  // (a,c), at every δ
      a[k] = a[k] + twice(pl(count)) * harmonic[h];
      continue;
    }
    // The (a,b) and (c,d) products at lag h − δ, the (a,d) and (b,c) ones at h + δ.
    const Dd x = pl(count) + tail - pl(mm - lag);
    Dd c;
    if (mm >= 2 * lag)  // δ = h − L, with the squares of b and d
      c = (squares.over(lag, count) + squares.over(mm - lag, count) - twice(x)) * inv[lag];
    if (mm <= 2 * lag) c = c - twice(x) * inv[mm - lag];  // δ = L − h
    if (lag % 2 == 0 && mm >= lag + 2)                    // (b,d): 2δ = L
      c = c + twice(pl.over(h - lag / 2, count)) * inv[h - lag / 2];
    a[k] = a[k] + c;
  }
}

}  // namespace

bool theo1_lag_sums_pay(std::size_t n_phase, std::span<const std::size_t> m) {
  if (m.size() < 2) return false;
  // In units of one direct term (~0.5 ns): a product's pass ~2, a (lag, m) pair ~50.
  double direct = 0.0, pairs = 0.0;
  for (std::size_t v : m) {
    direct += static_cast<double>(n_phase - v) * static_cast<double>(v / 2);
    pairs += static_cast<double>(v);
  }
  const double m_max = static_cast<double>(*std::max_element(m.begin(), m.end()));
  return direct > 2.0 * static_cast<double>(n_phase) * m_max + 50.0 * pairs;
}

std::vector<long double> theo1_lag_totals(std::span<const double> s_in, std::span<const std::size_t> m,
                                          unsigned threads_in) {
  const std::size_t n_phase = s_in.size(), top = n_phase - 1;  // N: S_0..S_N
  std::vector<double> s(s_in.begin(), s_in.end());
  s.resize(n_phase + 4, 0.0);
  std::vector<std::size_t> f(m.begin(), m.end());  // the factors ascending
  std::sort(f.begin(), f.end());
  const std::size_t m_max = f.back();
  std::vector<Dd> inv(m_max + 1), harmonic(m_max / 2 + 1);  // 1/j; H_h = Σ_{j≤h} 1/j
  for (std::size_t j = 1; j <= m_max; ++j) inv[j] = reciprocal(static_cast<double>(j));
  for (std::size_t h = 1; h < harmonic.size(); ++h) harmonic[h] = harmonic[h - 1] + inv[h];
  Prefix squares{std::vector<double>(n_phase + 1), std::vector<double>(n_phase + 1)};  // P_0
  prefix_products(s.data(), n_phase, 0, 1, &squares);

  // Jobs: groups of four lags, in fixed stripes (parallel_for.hpp).
  const std::size_t groups = (m_max + 3) / 4;
  std::vector<std::vector<Dd>> acc(lag_stripes, std::vector<Dd>(f.size()));
  parallel_for(lag_stripes, threads_for_terms(threads_in, n_phase * m_max), [&](std::size_t t) {
    Prefix p[4];
    for (Prefix& q : p) q = {std::vector<double>(n_phase + 1), std::vector<double>(n_phase + 1)};
    for (std::size_t grp = t; grp < groups; grp += lag_stripes) {
      const std::size_t lag0 = 1 + 4 * grp, g = std::min<std::size_t>(4, m_max + 1 - lag0);
      prefix_products(s.data(), n_phase, lag0, g, p);
      for (std::size_t k = 0; k < g; ++k) {
        const std::size_t lag = lag0 + k;
        const auto from = static_cast<std::size_t>(std::lower_bound(f.begin(), f.end(), lag) - f.begin());
        add_lag_terms(p[k], squares, lag, top, f, from, inv.data(), harmonic.data(), acc[t].data());
      }
    }
  });
  std::vector<long double> totals(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(std::lower_bound(f.begin(), f.end(), m[i]) - f.begin());
    const std::size_t mm = m[i], h = mm / 2, count = top + 1 - mm;
    // The squares: a and c at every δ, b = d = h at δ = 0 twice (2δ = 0).
    Dd sum = (squares.over(0, count) + squares.over(mm, count)) * harmonic[h] + twice(squares.over(h, count)) * inv[h];
    for (const auto& per_thread : acc) sum = sum + per_thread[k];
    totals[i] = to_long_double(sum);
  }
  return totals;
}

}  // namespace resotherm::analysis::detail
