#include "resotherm/analysis/noise_identification.hpp"

#include <algorithm>
#include <map>
#include <utility>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "parallel_for.hpp"

#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

// Block means of m consecutive rates (the τ = m·τ0 averages).
std::vector<double> block_means(std::span<const double> rate, std::size_t m) {
  std::vector<double> out(rate.size() / m);
  for (std::size_t k = 0; k < out.size(); ++k) {
    double s = 0;
    for (std::size_t i = 0; i < m; ++i) s += rate[k * m + i];
    out[k] = s / static_cast<double>(m);
  }
  return out;
}

// Removes the least-squares line (frequency drift) in place.
void remove_line(std::vector<double>& v) {
  const auto n = static_cast<double>(v.size());
  const double t_mean = (n - 1) / 2;
  double v_mean = 0;
  for (double x : v) v_mean += x;
  v_mean /= n;
  double stt = 0, stv = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double t = static_cast<double>(i) - t_mean;
    stt += t * t;
    stv += t * (v[i] - v_mean);
  }
  const double slope = stt > 0 ? stv / stt : 0;
  for (std::size_t i = 0; i < v.size(); ++i) v[i] -= v_mean + slope * (static_cast<double>(i) - t_mean);
}

// Riley & Greenhall eq. (2): lag-1 autocorrelation about the mean.
double lag1_autocorrelation(const std::vector<double>& v) {
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double num = 0, den = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double a = v[i] - mean;
    den += a * a;
    if (i + 1 < v.size()) num += a * (v[i + 1] - mean);
  }
  return den > 0 ? num / den : 0;
}

// B1(N, μ) = N(1 − N^μ) / (2(N − 1)(1 − 2^μ)), the expected ratio of the
// N-sample variance to the Allan variance (Barnes 1969; NIST SP 1065
// §5.2.5), with its limit at μ = 0.
double b1_expected(double n, int mu) {
  if (mu == 0) return n * std::log(n) / (2 * (n - 1) * std::numbers::ln2);
  return n * (1 - std::pow(n, mu)) / (2 * (n - 1) * (1 - std::pow(2.0, mu)));
}

// μ, the τ exponent of the Allan variance, for α (white and flicker PM
// share μ = −2).
int mu_of_alpha(int alpha) { return alpha >= 1 ? -2 : -alpha - 1; }

// Overlapping Allan and modified Allan variances at m from the second
// differences of phase, second(i) = x[i+2m] − 2x[i+m] + x[i], i < count
// (the common τ0 cancels in their ratio: phase in units of rate·τ0).
template <class Second>
double mod_to_allan_ratio_of(const Second& second, std::size_t count, std::size_t m) {
  if (count < m) return 1;
  // One pass: AVAR from each second difference, MVAR from the sums of m
  // consecutive ones (SP 1065 eq. (14)), a window moved along.
  double avar = 0, window = 0, mvar = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double s = second(i);
    avar += s * s;
    window += i >= m ? s - second(i - m) : s;  // one add in the window's chain
    if (i + 1 >= m) mvar += window * window;
  }
  avar /= static_cast<double>(count);
  mvar /= static_cast<double>(count - m + 1) * static_cast<double>(m) * static_cast<double>(m);
  return avar > 0 ? mvar / avar : 1;
}

double mod_to_allan_ratio(std::span<const double> rate, std::size_t m) {
  std::vector<double> x(rate.size() + 1, 0.0);
  for (std::size_t i = 0; i < rate.size(); ++i) x[i + 1] = x[i] + rate[i];
  const auto second = [&](std::size_t i) { return x[i + 2 * m] - 2 * x[i + m] + x[i]; };
  return mod_to_allan_ratio_of(second, x.size() - 2 * m, m);
}

// R(n) expected for white PM (1/m) and flicker PM (NIST SP 1065 Table 6
// variances with the measurement bandwidth f_h = 1/(2τ0): 2πf_hτ = πm).
double rn_white_pm(double m) { return 1 / m; }
double rn_flicker_pm(double m) {
  const double pi2 = std::numbers::pi * std::numbers::pi;
  const double avar = (1.038 + 3 * std::log(std::numbers::pi * m)) / (4 * pi2);
  const double mvar = 3 * std::log(256.0 / 27.0) / (8 * pi2);
  return std::min(1.0, mvar / avar);
}

// White (2) or flicker (1) PM from R(n) read at factor rn_m ≥ 2: the side
// of the geometric mean of the two expectations it falls on.
int pm_alpha(double rn, std::size_t rn_m) {
  const auto m = static_cast<double>(rn_m);
  return rn < std::sqrt(rn_white_pm(m) * rn_flicker_pm(m)) ? 2 : 1;
}

// The power-of-two factor at or below m where R(n) is read.
std::size_t rn_factor(std::size_t m) {
  std::size_t rn_m = 1;
  while (2 * rn_m <= m) rn_m *= 2;
  return rn_m;
}

// Below this factor the lag-1 ACF's PM type stands (see the header).
constexpr std::size_t min_rn_factor = 4;

// R(n) at each power-of-two factor, computed once (from the rates or the
// running sums).
class RnCache {
 public:
  template <class Compute>
  double at(std::size_t rn_m, const Compute& compute) {
    auto [it, fresh] = values_.try_emplace(rn_m, 0.0);
    if (fresh) it->second = compute(rn_m);
    return it->second;
  }
  // Computes the factors not yet held, in parallel.
  template <class Compute>
  void fill(std::vector<std::size_t> factors, unsigned threads, const Compute& compute) {
    std::sort(factors.begin(), factors.end());
    factors.erase(std::unique(factors.begin(), factors.end()), factors.end());
    std::erase_if(factors, [&](std::size_t f) { return values_.contains(f); });
    std::vector<double> v(factors.size());
    detail::parallel_for(factors.size(), threads, [&](std::size_t i) { v[i] = compute(factors[i]); });
    for (std::size_t i = 0; i < factors.size(); ++i) values_[factors[i]] = v[i];
  }

 private:
  std::map<std::size_t, double> values_;
};

// A lag-1 ACF estimate at or beyond flicker PM (α_float ≥ 1) at m ≥ 4 has
// its type decided by R(n). Below α_float = 1 the ACF sees some FM noise in
// the mix, which R(n)'s two expectations do not allow for.
bool needs_rn(const NoiseEstimate& e) { return e.alpha_float >= 1 && e.m >= min_rn_factor; }

template <class Rn>
NoiseEstimate split_pm_by_rn(NoiseEstimate e, const Rn& rn_at) {
  if (!needs_rn(e)) return e;
  const std::size_t rn_m = rn_factor(e.m);
  e.alpha = pm_alpha(rn_at(rn_m), rn_m);
  e.method = NoiseMethod::lag1_rn;
  return e;
}


// B1 ratio of the block means v, then R(n) (rn_ratio(), computed only when
// needed) to split white from flicker PM. rn_ratio() returns R(n) and the
// factor it was read at (see b1_from_sums).
template <class RnRatio>
NoiseEstimate b1_estimate(const std::vector<double>& v, std::size_t m, int alpha_min, const RnRatio& rn_ratio) {
  const auto n = static_cast<double>(v.size());
  double mean = 0;
  for (double x : v) mean += x;
  mean /= n;
  double var = 0, avar = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    var += (v[i] - mean) * (v[i] - mean);
    if (i + 1 < v.size()) avar += (v[i + 1] - v[i]) * (v[i + 1] - v[i]);
  }
  var /= n - 1;
  avar /= 2 * (n - 1);
  const double b1 = avar > 0 ? var / avar : 1;

  // Highest μ whose lower boundary (geometric mean with the next lower
  // type's B1) the observed ratio exceeds.
  NoiseEstimate e;
  e.m = m;
  e.method = NoiseMethod::b1_ratio;
  int alpha = 1;  // μ = −2 until shown otherwise
  for (int a = alpha_min; a <= 0; ++a) {
    const double boundary = std::sqrt(b1_expected(n, mu_of_alpha(a)) * b1_expected(n, mu_of_alpha(a + 1)));
    if (b1 > boundary) {
      alpha = a;
      break;
    }
  }
  if (alpha == 1 && m > 1) {  // white or flicker PM: R(n) splits them
    const auto [rn, rn_m] = rn_ratio();
    alpha = rn_m > 1 ? pm_alpha(rn, rn_m) : 1;
  }
  e.alpha = alpha;
  e.alpha_float = alpha;
  return e;
}

// Which estimator applies with this many averaged points (see the header).
NoiseMethod method_for(std::size_t n_samples, std::size_t m, const NoiseIdOptions& options) {
  const std::size_t points = m == 0 ? 0 : n_samples / m;
  if (points >= options.min_acf_points && points >= 3) return NoiseMethod::lag1_acf;
  if (points >= std::max<std::size_t>(options.min_b1_points, 4)) return NoiseMethod::b1_ratio;
  return NoiseMethod::neighbour;
}

// Where too few averaged points remain to identify the noise (fewer than
// min_b1_points), α is taken from the largest power-of-two factor that still
// has enough: one fixed reference, so that a τ's α does not depend on which
// other τ were asked for (on an octave grid it is the nearest shorter τ).
std::size_t fallback_factor(std::size_t n_samples, const NoiseIdOptions& options) {
  const std::size_t min_points = std::max<std::size_t>(options.min_b1_points, 4);
  std::size_t m = 1;
  while (n_samples / (2 * m) >= min_points) m *= 2;
  return m;
}

void fill_from_reference(std::vector<NoiseEstimate>& out, const std::vector<bool>& known,
                         std::span<const std::size_t> m, const NoiseEstimate& reference) {
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (known[i]) continue;
    out[i].m = m[i];
    out[i].method = NoiseMethod::neighbour;
    out[i].alpha = reference.alpha;
    out[i].alpha_float = reference.alpha;
  }
}

// Rounds the lag-1 ACF result (shared by both forms).
NoiseEstimate lag1_estimate(std::size_t m, int d, double delta, int d_max) {
  NoiseEstimate e;
  e.m = m;
  e.method = NoiseMethod::lag1_acf;
  e.d = d;
  e.delta = delta;
  e.alpha_float = -2 * (delta + d);
  // Round half to even, as numpy (allantools) does.
  const int a = -static_cast<int>(std::nearbyint(2 * delta)) - 2 * d;
  e.alpha = std::clamp(a, -2 * d_max, 2);
  return e;
}

// Lag-1 moments of one series: Σx, Σx², Σx_i·x_{i+1}, first and last
// point. The series here have a mean near zero (detrended, or differences
// of a detrended series), so the mean is removed afterwards without
// cancellation: Σ(x−μ)² = Σx² − μΣx.
struct SeriesMoments {
  std::size_t count = 0;
  double sum = 0, sum_sq = 0, sum_lag = 0, first = 0, last = 0;
  // Riley & Greenhall eq. (2).
  double lag1_autocorrelation() const noexcept {
    const double n = static_cast<double>(count);
    const double mu = sum / n;
    const double den = sum_sq - mu * sum;
    const double num = sum_lag - mu * (2 * sum - first - last) + (n - 1) * mu * mu;
    return den > 0 ? num / den : 0;
  }
};

constexpr std::size_t max_differences = 2;
constexpr std::size_t max_levels = max_differences + 1;

// Least-squares slope, per sample, of the rates' coarse block means
// V_j = (S[(j+1)M] − S[jM])/M, j < J (≤ 4096 of them, M = N/J samples
// each), fitted over the blocks inside the first `span` samples. It only
// has to be close: it takes most of a drift out of the moments below before
// the exact line is removed, so the removal cancels little.
struct CoarseMeans {
  std::size_t block = 1;
  std::vector<double> v;
  explicit CoarseMeans(std::span<const double> sums) {
    const std::size_t n = sums.size() - 1;
    const std::size_t count = std::min<std::size_t>(n, 4096);
    block = n / count;
    v.resize(count);
    for (std::size_t j = 0; j < count; ++j)
      v[j] = (sums[(j + 1) * block] - sums[j * block]) / static_cast<double>(block);
  }
  double slope_per_sample(std::size_t span) const noexcept {
    const std::size_t count = std::min(v.size(), span / block);
    if (count < 2) return 0;
    const double t_mean = (static_cast<double>(count) - 1) / 2;
    double stv = 0, stt = 0;
    for (std::size_t j = 0; j < count; ++j) {
      const double t = static_cast<double>(j) - t_mean;
      stv += t * v[j];
      stt += t * t;
    }
    return stv / stt / static_cast<double>(block);
  }
};

// One lag-1 averaging factor, fixed before the sweep. Its block means are
// v_k = (S[(k+1)m] − S[km])/m, k < points (the removed mean ȳ changes none
// of the statistics); the sweep takes moments of
//   u_k = v_k − (mean_v + provisional_slope·t_k),  t_k = k − (points − 1)/2,
// with mean_v = Σv/points exact from the telescoping sum and the slope from
// the coarse means; the least-squares line of u is removed afterwards.
struct Lag1Factor {
  std::size_t m, points, levels;
  double inv_m, t_mean, mean_v, slope;

  Lag1Factor(std::span<const double> sums, const CoarseMeans& coarse, std::size_t m_, int d_max)
      : m(m_), points((sums.size() - 1) / m_),
        levels(static_cast<std::size_t>(std::clamp(d_max, 0, static_cast<int>(max_differences))) + 1),
        inv_m(1.0 / static_cast<double>(m_)), t_mean((static_cast<double>(points) - 1) / 2),
        mean_v((sums[points * m] - sums[0]) / static_cast<double>(points * m)),
        slope(coarse.slope_per_sample(points * m) * static_cast<double>(m)) {}

  // u_k from the sums at the block's ends, S[(k+1)m] and S[km], and t_k.
  double u(double s_end, double s_start, double t) const noexcept {
    return (s_end - s_start) * inv_m - (mean_v + slope * t);
  }
};

// Moments of u (level 0) and of its d-th differences (levels d = 1, 2;
// later − earlier, level d's first point at block d) over one thread's
// blocks [k_begin, k_end): Σx, Σx², Σx_k·x_{k+1} (the pair straddling
// k_begin included), level 0 also Σt·u. `last` carries each level's latest
// point between chunks. Ranges of the same factor add up (see combine()).
struct Lag1Partial {
  std::size_t k_begin = 0, k_end = 0, next = 0;
  double sum_tu = 0;
  std::array<double, max_levels> sum{}, sum_sq{}, sum_lag{}, first{}, last{};
};

template <std::size_t L>
void add_blocks(const Lag1Factor& f, Lag1Partial& p, const double* sums, std::size_t k0, std::size_t k1) noexcept {
  // Locals (two lanes, even and odd k, halving the add latency chains):
  // stores into p could alias the sums.
  double sum[2][L] = {}, sq[2][L] = {}, lag[2][L] = {}, tu[2] = {0, 0}, last[L];
  for (std::size_t d = 0; d < L; ++d) last[d] = p.last[d];
  const Lag1Factor factor = f;  // a local copy: kept in registers whatever p's stores alias
  const std::size_t m = factor.m;
  double t = static_cast<double>(k0) - factor.t_mean;  // exact: half-integers ≪ 2^53
  double s_prev = sums[k0 * m];
  std::size_t k = k0;
  const auto u_next = [&] {
    const double s_next = sums[(k + 1) * m];
    const double u = factor.u(s_next, s_prev, t);
    s_prev = s_next;
    return u;
  };
  for (; k < k1 && k < L; ++k, t += 1) {  // the levels' first points (thread 0 only)
    double x = u_next();
    tu[0] += t * x;
    for (std::size_t d = 0; d < L && d <= k; ++d) {
      if (k == d) p.first[d] = x;
      else lag[0][d] += last[d] * x;
      sum[0][d] += x;
      sq[0][d] += x * x;
      const double prev = last[d];
      last[d] = x;
      x -= prev;
    }
  }
  const auto step = [&](std::size_t lane) {
    double x = u_next();
    tu[lane] += t * x;
    for (std::size_t d = 0; d < L; ++d) {
      lag[lane][d] += last[d] * x;
      sum[lane][d] += x;
      sq[lane][d] += x * x;
      const double prev = last[d];
      last[d] = x;
      x -= prev;
    }
    ++k;
    t += 1;
  };
  while (k + 2 <= k1) {
    step(0);
    step(1);
  }
  if (k < k1) step(0);
  p.sum_tu += tu[0] + tu[1];
  for (std::size_t d = 0; d < L; ++d) {
    p.sum[d] += sum[0][d] + sum[1][d];
    p.sum_sq[d] += sq[0][d] + sq[1][d];
    p.sum_lag[d] += lag[0][d] + lag[1][d];
    p.last[d] = last[d];
  }
}

void add_blocks(const Lag1Factor& f, Lag1Partial& p, const double* sums, std::size_t k0, std::size_t k1) noexcept {
  if (f.levels == 1) add_blocks<1>(f, p, sums, k0, k1);
  else if (f.levels == 2) add_blocks<2>(f, p, sums, k0, k1);
  else add_blocks<3>(f, p, sums, k0, k1);
}

// A range starting past the first points (k_begin ≥ levels) first runs the
// difference cascade over the `levels` blocks before it, so `last` holds
// every level's point at k_begin − 1.
void start_range(const Lag1Factor& f, Lag1Partial& p, const double* sums) noexcept {
  p.next = p.k_begin;
  if (p.k_begin == 0) return;
  for (std::size_t k = p.k_begin - f.levels; k < p.k_begin; ++k) {
    double x = f.u(sums[(k + 1) * f.m], sums[k * f.m], static_cast<double>(k) - f.t_mean);
    for (std::size_t d = 0; d < f.levels; ++d) {
      const double prev = p.last[d];
      p.last[d] = x;
      x -= prev;
    }
  }
}

// One thread's share: samples [s0, s1) read in chunks that stay in cache
// while every factor takes its blocks ending in the chunk (one pass over
// memory for all τ); each factor's last range ends at its last block.
void sweep(std::span<const double> sums, std::span<const Lag1Factor> factors, std::span<Lag1Partial> parts,
           std::size_t s0, std::size_t s1) {
  constexpr std::size_t chunk = std::size_t{1} << 15;
  for (std::size_t i = 0; i < factors.size(); ++i) start_range(factors[i], parts[i], sums.data());
  for (std::size_t end = s0; end < s1;) {
    end = std::min(s1, end + chunk);
    for (std::size_t i = 0; i < factors.size(); ++i) {
      Lag1Partial& p = parts[i];
      const std::size_t k1 = end == s1 ? p.k_end : std::min(p.k_end, end / factors[i].m);
      if (k1 > p.next) add_blocks(factors[i], p, sums.data(), p.next, k1);
      p.next = std::max(p.next, k1);
    }
  }
}

// The ranges' moments added; level 0 then has the least-squares line of u,
// x_k = u_k − (a + b·t_k) with a = Σu/n, b = Σtu/Σt², removed
// algebraically (Σt = 0, Σt² = n(n²−1)/12; sums over k < n − 1 of t_k,
// t_k², t_k·u_{k+1} and t_{k+1}·u_k follow from Σtu, the first and last
// u, and t_{k+1} = t_k + 1):
//   Σx² = Σu² − n·a² − b²·Σt²
//   Σx_k·x_{k+1} = Σu_k·u_{k+1} − a(2Σu − u_0 − u_{n−1})
//                  − b(2Σtu + (t̄ + 1)(u_0 − u_{n−1})) + (n − 1)a² + b²(Σt² − t̄² − t̄)
// (t̄ = (n − 1)/2). The terms removed are small: u is nearly detrended
// already. The differences' lag-1 autocorrelation is unchanged by the line
// (it adds a constant to the first differences, none to the second).
std::array<SeriesMoments, max_levels> combine(const Lag1Factor& f, std::span<const Lag1Partial> ranges) {
  std::array<SeriesMoments, max_levels> level{};
  double sum_tu = 0;
  for (const Lag1Partial& p : ranges) {
    if (p.k_end <= p.k_begin) continue;
    sum_tu += p.sum_tu;
    for (std::size_t d = 0; d < f.levels; ++d) {
      level[d].sum += p.sum[d];
      level[d].sum_sq += p.sum_sq[d];
      level[d].sum_lag += p.sum_lag[d];
      if (p.k_begin == 0) level[d].first = p.first[d];
      level[d].last = p.last[d];
    }
  }
  for (std::size_t d = 0; d < f.levels; ++d) level[d].count = f.points > d ? f.points - d : 0;
  SeriesMoments& u = level[0];
  const double n = static_cast<double>(f.points), tm = f.t_mean;
  const double stt = n * (n * n - 1) / 12;
  const double a = u.sum / n, b = stt > 0 ? sum_tu / stt : 0;
  SeriesMoments x;
  x.count = u.count;
  x.sum = 0;  // Σx = Σu − n·a − b·Σt
  x.sum_sq = u.sum_sq - a * u.sum - b * sum_tu;
  x.sum_lag = u.sum_lag - a * (2 * u.sum - u.first - u.last) - b * (2 * sum_tu + (tm + 1) * (u.first - u.last)) +
              (n - 1) * a * a + b * b * (stt - tm * tm - tm);
  x.first = u.first - a + b * tm;
  x.last = u.last - a - b * tm;
  level[0] = x;
  return level;
}

NoiseEstimate lag1_from_levels(const Lag1Factor& f, const std::array<SeriesMoments, max_levels>& level, int d_max) {
  for (int d = 0;; ++d) {
    const auto& s = level[static_cast<std::size_t>(d)];
    const double r1 = s.lag1_autocorrelation();
    const double delta = r1 / (1 + r1);
    if (delta < 0.25 || d >= d_max || static_cast<std::size_t>(d) + 1 >= f.levels || s.count < 4)
      return lag1_estimate(f.m, d, delta, d_max);
  }
}

// B1 / R(n) from the running sums (see identify_noise_b1).
// R(n) costs O(N) per factor, B1 only O(N/m): on a dense grid (--taus all:
// thousands of factors with 8..30 points) R(n) is read at the power-of-two
// factor at or below m, once each (`rn_at`, an RnCache). A fixed rule, so a τ's α
// does not depend on the other τ asked for; on octave grids it is exact.
template <class Rn>
NoiseEstimate b1_from_sums(std::span<const double> sums, std::size_t m, int alpha_min, const Rn& rn_at) {
  const std::size_t points = (sums.size() - 1) / m;
  std::vector<double> v(points);
  for (std::size_t k = 0; k < points; ++k)
    v[k] = (sums[(k + 1) * m] - sums[k * m]) / static_cast<double>(m);
  const std::size_t rn_m = rn_factor(m);
  return b1_estimate(v, m, alpha_min, [&] { return std::pair{rn_at(rn_m), rn_m}; });
}

// R(n) from the running sums at factor m.
double rn_from_sums(std::span<const double> sums, std::size_t m) {
  const auto second = [&](std::size_t i) { return sums[i + 2 * m] - 2 * sums[i + m] + sums[i]; };
  return mod_to_allan_ratio_of(second, sums.size() - 2 * m, m);
}

}  // namespace

NoiseIdOptions noise_id_options(Statistic stat) noexcept {
  NoiseIdOptions o;
  o.d_max = stat == Statistic::hdev || stat == Statistic::ohdev || stat == Statistic::htotdev ? 2 : 1;  // Hadamard family
  return o;
}

NoiseEstimate identify_noise_lag1(std::span<const double> rate, std::size_t m, int d_max) {
  if (m < 1 || rate.size() / m < 3) throw DataError("identify_noise_lag1: fewer than 3 averaged points");
  std::vector<double> v = block_means(rate, m);
  remove_line(v);
  for (int d = 0;; ++d) {
    const double r1 = lag1_autocorrelation(v);
    const double delta = r1 / (1 + r1);
    if (delta < 0.25 || d >= d_max || v.size() < 4) return lag1_estimate(m, d, delta, d_max);
    for (std::size_t i = 0; i + 1 < v.size(); ++i) v[i] = v[i + 1] - v[i];
    v.pop_back();
  }
}

NoiseEstimate identify_noise_b1(std::span<const double> rate, std::size_t m, int alpha_min) {
  if (m < 1 || rate.size() / m < 4) throw DataError("identify_noise_b1: fewer than 4 averaged points");
  return b1_estimate(block_means(rate, m), m, alpha_min, [&] { return std::pair{mod_to_allan_ratio(rate, m), m}; });
}

std::vector<NoiseEstimate> identify_noise(std::span<const double> rate, std::span<const std::size_t> m,
                                          const NoiseIdOptions& options) {
  std::vector<NoiseEstimate> out(m.size());
  std::vector<bool> known(m.size(), false);
  RnCache rn;
  const auto rn_at = [&](std::size_t rn_m) { return rn.at(rn_m, [&](std::size_t f) { return mod_to_allan_ratio(rate, f); }); };
  for (std::size_t i = 0; i < m.size(); ++i) {
    switch (method_for(rate.size(), m[i], options)) {
      case NoiseMethod::lag1_acf: out[i] = split_pm_by_rn(identify_noise_lag1(rate, m[i], options.d_max), rn_at); break;
      case NoiseMethod::b1_ratio: {
        const std::size_t rn_m = rn_factor(m[i]);  // as from the sums
        out[i] = b1_estimate(block_means(rate, m[i]), m[i], -2 * options.d_max,
                             [&] { return std::pair{rn_at(rn_m), rn_m}; });
        break;
      }
      case NoiseMethod::lag1_rn:
      case NoiseMethod::neighbour: continue;
    }
    known[i] = true;
  }
  if (std::find(known.begin(), known.end(), false) != known.end()) {
    const std::size_t reference[] = {fallback_factor(rate.size(), options)};
    // Too short a record for even the reference: α = 0 (white FM), as before.
    const bool identifiable = method_for(rate.size(), reference[0], options) != NoiseMethod::neighbour;
    fill_from_reference(out, known, m, identifiable ? identify_noise(rate, reference, options).front() : NoiseEstimate{});
  }
  return out;
}

std::vector<NoiseEstimate> identify_noise(const CentredPhase& phase, std::span<const std::size_t> m,
                                          const NoiseIdOptions& options) {
  const std::span<const double> sums(phase.sums);
  const std::size_t n = phase.n_samples();
  std::vector<NoiseEstimate> out(m.size());
  std::vector<bool> known(m.size(), false);
  std::vector<Lag1Factor> lag1;
  std::vector<std::size_t> lag1_index;
  std::optional<CoarseMeans> coarse;
  RnCache rn;
  const auto rn_of = [&](std::size_t f) { return rn_from_sums(sums, f); };
  const auto rn_at = [&](std::size_t rn_m) { return rn.at(rn_m, rn_of); };
  for (std::size_t i = 0; i < m.size(); ++i) {
    switch (method_for(n, m[i], options)) {
      case NoiseMethod::lag1_acf:
        if (!coarse) coarse.emplace(sums);
        lag1.emplace_back(sums, *coarse, m[i], options.d_max);
        lag1_index.push_back(i);
        break;
      case NoiseMethod::b1_ratio: out[i] = b1_from_sums(sums, m[i], -2 * options.d_max, rn_at); break;
      case NoiseMethod::lag1_rn:
      case NoiseMethod::neighbour: continue;
    }
    known[i] = true;
  }
  // One sweep over the sums, split into one range of samples per thread;
  // each factor's blocks go to the thread whose range holds their end
  // (thread 0 keeps the first `levels` blocks).
  const unsigned threads = lag1.empty() ? 1 : detail::threads_for_samples(n);
  const std::size_t f = lag1.size();
  std::vector<std::size_t> s(threads + 1);
  for (unsigned t = 0; t <= threads; ++t) s[t] = n / threads * t + (t == threads ? n % threads : 0);
  std::vector<Lag1Partial> parts(threads * f);
  for (std::size_t i = 0; i < f; ++i)
    for (unsigned t = 0; t < threads; ++t) {
      const auto boundary = [&](unsigned u) {
        if (u == 0) return std::size_t{0};
        if (u == threads) return lag1[i].points;
        return std::clamp(s[u] / lag1[i].m, std::min(lag1[i].levels, lag1[i].points), lag1[i].points);
      };
      parts[t * f + i].k_begin = boundary(t);
      parts[t * f + i].k_end = boundary(t + 1);
    }
  detail::parallel_for(threads, threads, [&](std::size_t t) {
    sweep(sums, lag1, std::span(parts).subspan(t * f, f), s[t], s[t + 1]);
  });
  std::vector<Lag1Partial> ranges(threads);
  std::vector<std::size_t> rn_factors;
  for (std::size_t i = 0; i < f; ++i) {
    for (unsigned t = 0; t < threads; ++t) ranges[t] = parts[t * f + i];
    out[lag1_index[i]] = lag1_from_levels(lag1[i], combine(lag1[i], ranges), options.d_max);
    if (needs_rn(out[lag1_index[i]])) rn_factors.push_back(rn_factor(lag1[i].m));
  }
  rn.fill(std::move(rn_factors), threads, rn_of);
  for (std::size_t i : lag1_index) out[i] = split_pm_by_rn(out[i], rn_at);
  if (std::find(known.begin(), known.end(), false) != known.end()) {
    const std::size_t reference[] = {fallback_factor(n, options)};
    const bool identifiable = method_for(n, reference[0], options) != NoiseMethod::neighbour;
    fill_from_reference(out, known, m, identifiable ? identify_noise(phase, reference, options).front() : NoiseEstimate{});
  }
  return out;
}

const char* noise_method_name(NoiseMethod method) noexcept {
  switch (method) {
    case NoiseMethod::lag1_acf: return "lag1_acf";
    case NoiseMethod::lag1_rn: return "lag1_rn";
    case NoiseMethod::b1_ratio: return "b1_rn";
    case NoiseMethod::neighbour: return "neighbour";
  }
  return "";
}

std::vector<int> alphas(const std::vector<NoiseEstimate>& estimates) {
  std::vector<int> a;
  a.reserve(estimates.size());
  for (const auto& e : estimates) a.push_back(e.alpha);
  return a;
}

}  // namespace resotherm::analysis
