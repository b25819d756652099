#include "subsequence_lag_sums.hpp"

#include <algorithm>
#include <cstdint>

#include "double_double.hpp"
#include "parallel_for.hpp"
#include "target_clones.hpp"

namespace resotherm::analysis::detail {
namespace {

using i64 = std::int64_t;

// r(d) of the header: the kernel's linear autocorrelation.
constexpr i64 r_lin(i64 d, i64 m) {
  d = d < 0 ? -d : d;
  return d <= m ? 6 * m - 10 * d : d <= 2 * m ? 5 * d - 9 * m : d <= 3 * m ? 3 * m - d : 0;
}
constexpr i64 rho(i64 c, i64 m) { return r_lin(c, m) + r_lin(6 * m - c, m); }  // 0 ≤ c ≤ 6m

constexpr i64 lambda(i64 k, i64 m) {  // 0 ≤ k ≤ 3m; 2m³ fits for m < 2^20
  if (k == 0 || k == 3 * m) return 2 * m * m * m - m;
  if (k <= m) return 11 * k * k - 12 * m * k;
  if (k <= 2 * m) return -10 * k * k + 30 * m * k - 21 * m * m;
  return 11 * k * k - 54 * m * k + 63 * m * m;
}

// The slopes' steps of ρ at c = p·m, p = 1..5 (its second difference there).
constexpr i64 kink[6] = {0, 15, -6, 2, -6, 15};

// G2_E and PV_e (the header's sums, W's from PV) for four lags lag0 + k,
// one cache line per u for each: g2[8u + 2k] the hi, + 1 the lo.
struct LagTables {
  std::vector<double> g2_, pv_;
  explicit LagTables(std::size_t n) : g2_(8 * (n + 3)), pv_(8 * (n + 3)) {}
  Dd g2(std::size_t u, std::size_t k) const { return {g2_[8 * u + 2 * k], g2_[8 * u + 2 * k + 1]}; }
  Dd pv(std::size_t u, std::size_t k) const { return {pv_[8 * u + 2 * k], pv_[8 * u + 2 * k + 1]}; }
};

// One pass over v = (vh0 + vl0, n points, then zeros) and V = (vh + vl) for
// the lags lag0..lag0 + 3: four chains of Dot2 sums each, P → G → G2 on v
// and PV on V.
RESOTHERM_FMA_CLONES
void build_tables(const double* vh0, const double* vl0, const double* vh, const double* vl, std::size_t n,
                  std::size_t lag0, LagTables& t) {
  double p_hi[4] = {}, p_lo[4] = {}, g_hi[4] = {}, g_lo[4] = {}, g2_hi[4] = {}, g2_lo[4] = {}, q_hi[4] = {},
         q_lo[4] = {};
  const std::size_t last = n - lag0 + 2;  // G2_E to u = n − E + 2, PV_e to n − e + 1
  for (std::size_t u = 0; u <= last; ++u) {
    for (std::size_t k = 0; k < 4; ++k) {
      t.g2_[8 * u + 2 * k] = g2_hi[k];
      t.g2_[8 * u + 2 * k + 1] = g2_lo[k];
      t.pv_[8 * u + 2 * k] = q_hi[k];
      t.pv_[8 * u + 2 * k + 1] = q_lo[k];
    }
    const double xh = vh0[u], xl = vl0[u], ah = vh[u], al = vl[u];
    for (std::size_t k = 0; k < 4; ++k) {
      add_to(g2_hi[k], g2_lo[k], g_hi[k], g_lo[k]);
      add_to(g_hi[k], g_lo[k], p_hi[k], p_lo[k]);
      const double yh = vh0[u + lag0 + k], yl = vl0[u + lag0 + k], q = xh * yh;
      add_to(p_hi[k], p_lo[k], q, std::fma(xh, yh, -q) + (xh * yl + xl * yh));
      const double bh = vh[u + lag0 + k], bl = vl[u + lag0 + k], r = ah * bh;
      add_to(q_hi[k], q_lo[k], r, std::fma(ah, bh, -r) + (ah * bl + al * bh));
    }
  }
}

struct Factor {
  std::size_t m, L, count, h1, h2;  // count: the header's M, subsequences
};

// What lag E of the tables (column k) adds to A of factor f (3m > E).
[[gnu::always_inline]] inline Dd a_terms(const LagTables& t, std::size_t k, std::size_t E, const Factor& f) {
  const i64 m = static_cast<i64>(f.m), e = static_cast<i64>(E), T = static_cast<i64>(f.L) - e;
  // The weight w(t) = ρ(E) + ρ(E+1+2t), t < T (ρ(E) = r(E): r(6m − E) = 0
  // for E < 3m), at t = 0 and 1. It is symmetric about (T−1)/2 (ρ(c) =
  // ρ(6m − c)), so w(T−1) = w0 and w(T−2) = w1 (w0 again when T = 2).
  const i64 re = r_lin(e, m), w0 = re + rho(e + 1, m), w1 = T > 1 ? re + rho(e + 3, m) : 0;
  // w(t) at t ∈ {−2, …, 1} ∪ {T−2, …, T+1}: zero outside [0, T).
  const auto w = [&](i64 s) { return s < 0 || s >= T ? 0 : std::min(s, T - 1 - s) == 0 ? w0 : w1; };
  Dd sum;
  const auto at = [&](i64 u, i64 c) {
    const std::size_t uu = static_cast<std::size_t>(u);
    sum = sum + (t.g2(uu + f.count, k) - t.g2(uu, k)) * Dd{static_cast<double>(c), 0.0};
  };
  // Σ_{t<T} w(t)(P_E(t+M) − P_E(t)) = Σ_u c(u)(G2_E(u+M) − G2_E(u)) (summing
  // by parts twice), c(u) = w(u) − 2w(u−1) + w(u−2), w extended by zeros: not
  // zero at the ends u = 0, 1, T, T + 1 (u = T is u = 1 when T = 1) and at
  // the kinks.
  const auto boundary = [&](i64 u) { at(u, w(u) - 2 * w(u - 1) + w(u - 2)); };
  boundary(0);
  boundary(1);
  if (T >= 2) boundary(T);
  boundary(T + 1);
  for (i64 p = 1; p <= 5; ++p) {
    // The kink of ρ at c = E + 1 + 2t = p·m, seen by c(u) centred on t = u − 1,
    // so at 2u = d: at one point (2·kink) when d is even, else split over two.
    const i64 d = p * m - e + 1;
    const auto inside = [&](i64 u) { return u >= 2 && u <= T - 1; };
    if (d % 2 == 0) {
      if (inside(d / 2)) at(d / 2, 2 * kink[p]);
    } else {
      if (inside((d - 1) / 2)) at((d - 1) / 2, kink[p]);
      if (inside((d + 1) / 2)) at((d + 1) / 2, kink[p]);
    }
  }
  return E == 0 ? twice(sum) : twice(twice(sum));
}

// What lag e adds to B and S of factor f (3m ≥ e).
[[gnu::always_inline]] inline void b_terms(const LagTables& t, std::size_t k, std::size_t e, const Factor& f, Dd& b,
                                           Dd& s) {
  const std::size_t a_points[4] = {f.L, f.h2, f.h1, 0};
  const double eps[4] = {1.0, -1.0, -1.0, 1.0};
  const i64 m = static_cast<i64>(f.m);
  // ε by point (h1 = h2 when L is even: −2 there, as a_points lists it twice).
  const auto eps_at = [&](std::size_t j) {
    return static_cast<double>((j == f.L) + (j == 0)) - static_cast<double>((j == f.h1) + (j == f.h2));
  };
  const auto pair = [&](std::size_t a, double ea, std::size_t j) {  // W(a, j), |a − j| = e
    const std::size_t lo = std::min(a, j);
    const Dd w = t.pv(lo + f.count, k) - t.pv(lo, k);
    const Dd lam = exact(lambda(static_cast<i64>(j), m));
    b = ea > 0 ? b + w * lam : b - w * lam;
    if (const double ej = eps_at(j); ej != 0.0) s = s + w * Dd{ea * ej, 0.0};
  };
  for (int i = 0; i < 4; ++i) {
    const std::size_t a = a_points[i];
    if (a + e <= f.L) pair(a, eps[i], a + e);
    if (e > 0 && a >= e) pair(a, eps[i], a - e);
  }
}

// C = (11m⁵ − m)/5 in two doubles (m² exact, so m⁴ is too).
Dd c_of(std::size_t m) {
  const double md = static_cast<double>(m);
  const Dd m2{md * md, 0.0};
  return ((m2 * m2 * Dd{11.0, 0.0} - Dd{1.0, 0.0}) * Dd{md, 0.0}) * reciprocal(5.0);
}

struct Acc {  // per factor, ascending
  std::vector<Dd> a, b, s;
};

// What the lags lag0..lag0 + 3 of the tables add to the factors f[o],
// o ≥ from (ascending, 3m ≥ lag0): factor by factor, so the points read
// move little from one to the next.
RESOTHERM_FMA_CLONES
void add_group(const LagTables& t, std::size_t lag0, const std::vector<Factor>& f, std::size_t from, Acc& acc) {
  for (std::size_t o = from; o < f.size(); ++o)
    for (std::size_t k = 0; k < 4 && lag0 + k <= f[o].L; ++k) {
      if (lag0 + k < f[o].L) acc.a[o] = acc.a[o] + a_terms(t, k, lag0 + k, f[o]);
      b_terms(t, k, lag0 + k, f[o], acc.b[o], acc.s[o]);
    }
}

}  // namespace

bool subsequence_lag_sums_pay(std::size_t n, std::span<const std::size_t> m) {
  if (m.size() < 2 || *std::max_element(m.begin(), m.end()) >= (std::size_t{1} << 20)) return false;
  // In units of one direct term (~0.24 ns): a lag's pass ~12 per point, a
  // (lag, m) pair ~300 (3m + 1 pairs per m; measured on --taus all at 10^4:
  // 13.2 s against 1.5 s).
  double direct = 0.0, pairs = 0.0;
  std::size_t m_max = 0;
  for (std::size_t v : m) {
    direct += static_cast<double>(n + 1 - 3 * v) * static_cast<double>(3 * v);
    pairs += static_cast<double>(3 * v + 1);
    m_max = std::max(m_max, v);
  }
  return direct > 12.0 * static_cast<double>(n) * static_cast<double>(3 * m_max) + 300.0 * pairs;
}

std::vector<long double> subsequence_lag_totals(std::span<const double> v_in, std::span<const std::size_t> m,
                                                unsigned threads_in) {
  const std::size_t n = v_in.size();
  constexpr std::size_t pad = 8;
  // Less its least-squares line (no change to any subsequence's x*), so the
  // products are on the scale of the variation.
  long double mean = 0.0L, slope = 0.0L, sxx = 0.0L;
  const long double centre = 0.5L * static_cast<long double>(n - 1);
  for (double x : v_in) mean += x;
  mean /= static_cast<long double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long double d = static_cast<long double>(i) - centre;
    slope += d * (v_in[i] - mean);
    sxx += d * d;
  }
  if (sxx > 0) slope /= sxx;
  // Any line will do, so it is start + step·i in doubles, and v less it is kept
  // in two doubles, exactly but for the last rounding of lo: rounded to one
  // double, that residual alone moved mtotdev at m = 1 by 3e-14.
  const double step = static_cast<double>(slope), start = static_cast<double>(mean - slope * centre);
  std::vector<double> v(n + pad, 0.0), v_lo(n + pad, 0.0), vh(n + 1 + pad, 0.0), vl(n + 1 + pad, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double bi = step * static_cast<double>(i), bi_lo = std::fma(step, static_cast<double>(i), -bi);
    const Dd line = two_sum(start, bi), r = two_sum(v_in[i], -line.hi);
    v[i] = r.hi;
    v_lo[i] = (r.lo - line.lo) - bi_lo;
  }
  Dd run;
  for (std::size_t i = 0; i < n; ++i) {  // V_i = Σ_{w<i} v_w in two doubles
    vh[i] = run.hi;
    vl[i] = run.lo;
    run = run + Dd{v[i], v_lo[i]};
  }
  vh[n] = run.hi;
  vl[n] = run.lo;

  std::vector<std::size_t> order(m.size());  // the factors ascending
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return m[a] < m[b]; });
  std::vector<Factor> f;
  for (std::size_t i : order) f.push_back({m[i], 3 * m[i], n + 1 - 3 * m[i], 3 * m[i] / 2, (3 * m[i] + 1) / 2});
  const std::size_t lag_max = f.back().L;
  const std::size_t groups = (lag_max + 4) / 4;  // of four lags, in fixed stripes (parallel_for.hpp)
  const std::vector<Dd> zeros(m.size());
  std::vector<Acc> acc(lag_stripes, Acc{zeros, zeros, zeros});
  parallel_for(lag_stripes, threads_for_terms(threads_in, n * lag_max), [&](std::size_t th) {
    LagTables t(n);
    for (std::size_t grp = th; grp < groups; grp += lag_stripes) {
      const std::size_t lag0 = 4 * grp;
      build_tables(v.data(), v_lo.data(), vh.data(), vl.data(), n, lag0, t);
      const auto from =
          std::lower_bound(f.begin(), f.end(), lag0, [](const Factor& x, std::size_t l) { return x.L < l; });
      add_group(t, lag0, f, static_cast<std::size_t>(from - f.begin()), acc[th]);
    }
  });
  std::vector<long double> totals(m.size());
  for (std::size_t o = 0; o < f.size(); ++o) {
    Dd a, b, s;
    for (const Acc& p : acc) {
      a = a + p.a[o];
      b = b + p.b[o];
      s = s + p.s[o];
    }
    const Dd inv = reciprocal(static_cast<double>(f[o].h1 * f[o].h2));
    const Dd total = a - twice(twice(b * inv)) + twice(c_of(f[o].m) * (s * inv * inv));
    totals[order[o]] = to_long_double(total);
  }
  return totals;
}

}  // namespace resotherm::analysis::detail
