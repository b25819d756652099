#include "resotherm/calib/thermal_lag_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/core.h>
#include <vector>

#include "resotherm/fit/f_distribution.hpp"

namespace resotherm::calib {

namespace {

struct Line {
  double k = 0, f0 = 0, rss = 0;
};

// Least-squares f = k·y + f0 in closed form (centred sums).
Line fit_line(const std::vector<double>& y, const std::vector<double>& f, std::size_t first) {
  const std::size_t n = y.size() - first;
  double my = 0, mf = 0;
  for (std::size_t i = first; i < y.size(); ++i) my += y[i], mf += f[i];
  my /= static_cast<double>(n), mf /= static_cast<double>(n);
  double syy = 0, syf = 0, sff = 0;
  for (std::size_t i = first; i < y.size(); ++i) {
    const double a = y[i] - my, b = f[i] - mf;
    syy += a * a, syf += a * b, sff += b * b;
  }
  Line l;
  if (!(syy > 0)) {
    l.rss = sff;
    return l;
  }
  l.k = syf / syy;
  l.f0 = mf - l.k * my;
  l.rss = std::max(0.0, sff - syf * syf / syy);
  return l;
}

// f = α·y1 + β·y2 + f0 in closed form (centred 2×2 normal equations);
// collinear y1, y2 (τ1 ≈ τ2) fall back to the line on y1.
struct Pair {
  double alpha = 0, beta = 0, f0 = 0, rss = 0, var_k_over_s2 = 0;
};
Pair fit_pair(const std::vector<double>& y1, const std::vector<double>& y2, const std::vector<double>& f, std::size_t first) {
  const auto n = static_cast<double>(y1.size() - first);
  double m1 = 0, m2 = 0, mf = 0;
  for (std::size_t i = first; i < y1.size(); ++i) m1 += y1[i], m2 += y2[i], mf += f[i];
  m1 /= n, m2 /= n, mf /= n;
  double s11 = 0, s12 = 0, s22 = 0, s1f = 0, s2f = 0, sff = 0;
  for (std::size_t i = first; i < y1.size(); ++i) {
    const double a = y1[i] - m1, b = y2[i] - m2, c = f[i] - mf;
    s11 += a * a, s12 += a * b, s22 += b * b, s1f += a * c, s2f += b * c, sff += c * c;
  }
  Pair p;
  const double det = s11 * s22 - s12 * s12;
  if (!(det > 1e-10 * s11 * s22)) {
    const Line l = fit_line(y1, f, first);
    p.alpha = l.k, p.f0 = l.f0, p.rss = l.rss, p.var_k_over_s2 = s11 > 0 ? 1.0 / s11 : HUGE_VAL;
    return p;
  }
  p.alpha = (s22 * s1f - s12 * s2f) / det;
  p.beta = (s11 * s2f - s12 * s1f) / det;
  p.f0 = mf - p.alpha * m1 - p.beta * m2;
  p.rss = std::max(0.0, sff - p.alpha * s1f - p.beta * s2f);
  p.var_k_over_s2 = (s22 + s11 - 2 * s12) / det;  // var(α + β)/s² from the inverse
  return p;
}

// Means of time, chamber temperature and frequency over consecutive blocks of block_s.
void block_means(std::span<const double> time_s, std::span<const double> chamber_c, std::span<const double> freq_hz,
                 double block, std::vector<double>& bt, std::vector<double>& bc, std::vector<double>& bf) {
  const std::size_t n = time_s.size();
  double st = 0, sc = 0, sf = 0;
  std::size_t m = 0;
  double start = time_s[0];
  for (std::size_t i = 0; i < n; ++i) {
    if (m > 0 && time_s[i] >= start + block) {
      bt.push_back(st / static_cast<double>(m)), bc.push_back(sc / static_cast<double>(m)), bf.push_back(sf / static_cast<double>(m));
      st = sc = sf = 0, m = 0, start = time_s[i];
    }
    st += time_s[i], sc += chamber_c[i], sf += freq_hz[i], ++m;
  }
  if (m > 0) bt.push_back(st / static_cast<double>(m)), bc.push_back(sc / static_cast<double>(m)), bf.push_back(sf / static_cast<double>(m));
}

// The search over (τ1 ≤ τ2) of an rss(τ1, τ2): grid, then Nelder–Mead; the
// best pair into b1, b2 and its rss returned.
template <typename Rss>
double search_lags(Rss&& rss_fn, const ThermalLagOptions& o, double& b1, double& b2) {
  // Grid: τ ∈ {0} ∪ log-spaced [tau_min, tau_max], τ1 ≤ τ2.
  std::vector<double> taus{0.0};
  const int g = std::max(2, o.grid_points);
  for (int i = 0; i < g; ++i)
    taus.push_back(o.tau_min_s * std::pow(o.tau_max_s / o.tau_min_s, static_cast<double>(i) / (g - 1)));
  double best = HUGE_VAL;
  for (std::size_t i = 0; i < taus.size(); ++i)
    for (std::size_t j = i; j < taus.size(); ++j) {
      const double v = rss_fn(taus[i], taus[j]);
      if (v < best) best = v, b1 = taus[i], b2 = taus[j];
    }
  // Nelder–Mead on (ln τ1, ln τ2); a τ of 0 enters as tau_min/4 (then maps back to 0 if it wins).
  const double floor_ln = std::log(o.tau_min_s / 4.0);
  auto to_tau = [&](double l) { return l <= floor_ln ? 0.0 : std::exp(l); };
  auto cost = [&](const std::array<double, 2>& p) {
    const double t1 = to_tau(std::min(p[0], p[1])), t2 = to_tau(std::max(p[0], p[1]));
    if (t2 > 4.0 * o.tau_max_s) return HUGE_VAL;
    return rss_fn(t1, t2);
  };
  auto ln_of = [&](double t) { return t > 0 ? std::log(t) : floor_ln; };
  std::array<std::array<double, 2>, 3> s{{{ln_of(b1), ln_of(b2)}, {ln_of(b1) + 0.15, ln_of(b2)}, {ln_of(b1), ln_of(b2) + 0.15}}};
  std::array<double, 3> v{cost(s[0]), cost(s[1]), cost(s[2])};
  for (int it = 0; it < o.refine_iterations; ++it) {
    std::array<int, 3> idx{0, 1, 2};
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return v[a] < v[b]; });
    const int lo = idx[0], mid = idx[1], hi = idx[2];
    if (std::abs(s[hi][0] - s[lo][0]) + std::abs(s[hi][1] - s[lo][1]) < 1e-5) break;
    const std::array<double, 2> c{0.5 * (s[lo][0] + s[mid][0]), 0.5 * (s[lo][1] + s[mid][1])};
    auto at = [&](double a) { return std::array<double, 2>{c[0] + a * (s[hi][0] - c[0]), c[1] + a * (s[hi][1] - c[1])}; };
    const auto xr = at(-1.0);
    const double vr = cost(xr);
    if (vr < v[lo]) {
      const auto xe = at(-2.0);
      const double ve = cost(xe);
      if (ve < vr) s[hi] = xe, v[hi] = ve; else s[hi] = xr, v[hi] = vr;
    } else if (vr < v[mid]) {
      s[hi] = xr, v[hi] = vr;
    } else {
      const auto xc = at(0.5);
      const double vc = cost(xc);
      if (vc < v[hi]) {
        s[hi] = xc, v[hi] = vc;
      } else {  // shrink towards the best
        for (int k : {mid, hi}) {
          s[k] = {0.5 * (s[k][0] + s[lo][0]), 0.5 * (s[k][1] + s[lo][1])};
          v[k] = cost(s[k]);
        }
      }
    }
  }
  const int best_i = static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
  if (v[best_i] < best) {
    b1 = to_tau(std::min(s[best_i][0], s[best_i][1]));
    b2 = to_tau(std::max(s[best_i][0], s[best_i][1]));
  }
  return std::min(best, v[best_i]);
}

}  // namespace

void two_pole_lag(std::span<const double> t, std::span<const double> u, double tau1_s, double tau2_s,
                  std::span<double> out) {
  if (t.empty()) return;
  double y1 = u[0], y2 = u[0];
  out[0] = u[0];
  // e^(−Δt/τ) recomputed only when Δt changes (regular logs: once).
  double last_dt = -1.0, a1 = 0.0, a2 = 0.0;
  auto step = [](double y0, double u0, double u1, double dt, double tau, double decay) {
    if (!(tau > 0.0)) return u1;
    const double st = (u1 - u0) / dt * tau;
    return u1 - st + (y0 - u0 + st) * decay;
  };
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    if (std::abs(dt - last_dt) > 1e-9 * dt) {  // (a 1e-9 change in Δt changes nothing measurable)
      last_dt = dt;
      a1 = tau1_s > 0.0 ? std::exp(-dt / tau1_s) : 0.0;
      a2 = tau2_s > 0.0 ? std::exp(-dt / tau2_s) : 0.0;
    }
    const double y1_new = step(y1, u[i - 1], u[i], dt, tau1_s, a1);
    y2 = step(y2, y1, y1_new, dt, tau2_s, a2);  // the second stage's input taken as linear over the step
    y1 = y1_new;
    out[i] = y2;
  }
}

ThermalLagFit fit_thermal_lag(std::span<const double> time_s, std::span<const double> chamber_c,
                              std::span<const double> freq_hz, const ThermalLagOptions& o) {
  ThermalLagFit r;
  const std::size_t n = time_s.size();
  if (n < 3 || chamber_c.size() != n || freq_hz.size() != n) {
    r.message = "the lag fit needs at least 3 rows of time, chamber temperature and frequency";
    return r;
  }
  // Blocks of block_s (widened so that there are at most max_blocks).
  const double span_s = time_s[n - 1] - time_s[0];
  const double block = std::max(o.block_s, span_s / static_cast<double>(std::max<std::size_t>(o.max_blocks, 3)));
  std::vector<double> bt, bc, bf;
  block_means(time_s, chamber_c, freq_hz, block, bt, bc, bf);
  r.blocks = bt.size();
  if (bt.size() < 3) {
    r.message = "the log is too short for a lag fit (fewer than 3 blocks)";
    return r;
  }
  const auto [cmin, cmax] = std::minmax_element(bc.begin(), bc.end());
  if (!(*cmax - *cmin > 0.5)) {
    r.message =
        fmt::format("the chamber temperature spans {:.3g} °C: no thermometer can be fitted from it", *cmax - *cmin);
    return r;
  }
  std::size_t first = 0;
  while (first < bt.size() && bt[first] < bt[0] + o.skip_s) ++first;
  if (bt.size() - first < 3) {
    r.message = "nothing left to fit after skip_s";
    return r;
  }
  std::vector<double> y(bt.size());
  auto rss_at = [&](double t1, double t2) {
    ++r.evaluations;
    two_pole_lag(bt, bc, t1, t2, y);
    return fit_line(y, bf, first).rss;
  };
  r.no_lag_residual_sd_hz = std::sqrt(rss_at(0, 0) / static_cast<double>(bt.size() - first - 2));
  double b1 = 0, b2 = 0;
  const double series_rss = search_lags(rss_at, o, b1, b2);
  // Parallel paths: T_res = w·L(τ1) + (1 − w)·L(τ2), w free. It holds the
  // cascade (w = τ1/(τ1 − τ2)) and a gain with a zero (a case that conducts
  // to the resonator by two routes); kept when it fits the blocks better
  // beyond chance (F-test of the one extra coefficient, p < 1e-3).
  std::vector<double> y1(bt.size()), y2(bt.size());
  auto pair_at = [&](double t1, double t2) {
    ++r.evaluations;
    two_pole_lag(bt, bc, t1, 0.0, y1);
    two_pole_lag(bt, bc, t2, 0.0, y2);
    return fit_pair(y1, y2, bf, first);
  };
  double p1 = 0, p2 = 0;
  const double parallel_rss = search_lags([&](double t1, double t2) { return pair_at(t1, t2).rss; }, o, p1, p2);
  const std::size_t m_fit = bt.size() - first;
  const double f_stat = (series_rss - parallel_rss) / (parallel_rss / static_cast<double>(m_fit - 5));
  const bool parallel = m_fit > 6 && parallel_rss > 0 && series_rss > parallel_rss &&
                        fit::f_upper_tail(f_stat, 1.0, static_cast<double>(m_fit - 5)) < 1e-3;
  if (parallel) {
    const Pair pr = pair_at(p1, p2);
    const double k = pr.alpha + pr.beta;
    r.parallel = true;
    r.path_weight = k != 0 ? pr.alpha / k : NAN;
    for (std::size_t i = 0; i < bt.size(); ++i) y[i] = k != 0 ? (pr.alpha * y1[i] + pr.beta * y2[i]) / k : y1[i];
    b1 = p1, b2 = p2;
    r.k_var_over_s2 = pr.var_k_over_s2;
  }
  if (!parallel) {
    two_pole_lag(bt, bc, b1, b2, y);
    ++r.evaluations;
  }
  const Line l = fit_line(y, bf, first);
  const std::size_t m = bt.size() - first;
  r.tau1_s = b1, r.tau2_s = b2;
  r.k_hz_per_c = l.k, r.f0_hz = l.f0;
  r.residual_sd_hz = std::sqrt(l.rss / static_cast<double>(m - 2));
  double my = 0, syy = 0, mf = 0, sff = 0, fmin = HUGE_VAL, fmax = -HUGE_VAL;
  for (std::size_t i = first; i < y.size(); ++i) my += y[i], mf += bf[i];
  my /= static_cast<double>(m), mf /= static_cast<double>(m);
  for (std::size_t i = first; i < y.size(); ++i) {
    syy += (y[i] - my) * (y[i] - my), sff += (bf[i] - mf) * (bf[i] - mf);
    r.max_residual_hz = std::max(r.max_residual_hz, std::abs(bf[i] - (l.k * y[i] + l.f0)));
    fmin = std::min(fmin, bf[i]), fmax = std::max(fmax, bf[i]);
  }
  // Standard errors of the line given τ (block means: the residual SD is that of a block).
  r.k_std_error = r.parallel ? r.residual_sd_hz * std::sqrt(r.k_var_over_s2) : r.residual_sd_hz / std::sqrt(syy);
  r.f0_std_error = r.residual_sd_hz * std::sqrt(1.0 / static_cast<double>(m) + my * my / syy);
  r.r_squared = sff > 0 ? 1.0 - l.rss / sff : NAN;
  r.nonlinearity = fmax > fmin ? r.max_residual_hz / (fmax - fmin) : 0.0;
  if (!(std::abs(r.k_hz_per_c) > 3.0 * r.k_std_error) || !std::isfinite(r.k_hz_per_c)) {
    r.message = fmt::format(
        "the frequency does not follow the lagged chamber temperature (k = {:.3g} ± {:.2g} "
        "Hz/°C): no thermometer",
        r.k_hz_per_c, r.k_std_error);
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace resotherm::calib
