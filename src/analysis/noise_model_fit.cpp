#include "resotherm/analysis/noise_model_fit.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "resotherm/analysis/confidence.hpp"
#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

constexpr std::size_t K = noise_term_count;
using Coefficients = std::array<double, K>;
constexpr double pi = std::numbers::pi;

// Power law α of S_y(f) ∝ f^α per term, for Greenhall & Riley's edf
// (the ramp, α = −3, is outside the Allan variance's range: its edf is
// taken as rate random walk's, the lowest valid).
constexpr std::array<int, K> term_alpha{2, 0, -1, -2, -2};

// The model's two-sided rate PSD per unit coefficient at x = π f τ0
// (IEEE 952 C.2–C.6): Q (white angle noise, discrete) 4 sin²x/τ0; N 1;
// B 1/(2πf) = τ0/(2x); K (discrete random walk) τ0²/(4 sin²x);
// R 1/(2πf)³ = τ0³/(8x³).
std::array<double, K> unit_psd(double x, double sin_x, double tau0) {
  const double s2 = sin_x * sin_x;
  return {4 * s2 / tau0, 1.0, tau0 / (2 * x), tau0 * tau0 / (4 * s2), tau0 * tau0 * tau0 / (8 * x * x * x)};
}

// Mean of sin⁴(y)·sin⁴(r·y) over y, r = m_b/m_a ≥ 1. With sin⁴y =
// (3 − 4 cos 2y + cos 4y)/8 the factors share a harmonic only for r = 1
// (mean of sin⁸ = 35/128) and r = 2 (cos 4y: 7/64); otherwise 9/64.
double mean_product(double r) {
  if (std::abs(r - 1) < 1e-9) return 35.0 / 128.0;
  if (std::abs(r - 2) < 1e-9) return 7.0 / 64.0;
  return 9.0 / 64.0;
}

// The quadrature of Cov(v̂_i, v̂_j) for one pair of averaging factors:
// nodes x with weights that already hold dx, |H_i|²·|H_j|² (or its mean
// where the grid does not resolve it) and the constant 4/(T π τ0); the
// integrand is then weight·S(x)².
struct PairQuadrature {
  std::vector<std::array<double, K>> psd;  // unit PSD per term at each node
  std::vector<double> weight;
};

PairQuadrature pair_quadrature(std::size_t mi, std::size_t mj, std::size_t n_samples, double tau0) {
  const double ma = static_cast<double>(std::min(mi, mj)), mb = static_cast<double>(std::max(mi, mj));
  const double x_top = pi / 2;
  const double x_low = pi / (2.0 * static_cast<double>(n_samples));  // f = 1/(2T): the ramp's PSD diverges below
  const double scale = 4.0 / (static_cast<double>(n_samples) * tau0 * pi * tau0);
  PairQuadrature q;
  const auto add = [&](double x, double dx, double osc) {
    const double sx = std::sin(x);
    q.psd.push_back(unit_psd(x, sx, tau0));
    q.weight.push_back(scale * dx * osc * 4.0 / (ma * ma * mb * mb * std::pow(sx, 4)));
  };
  const auto midpoints = [&](double a, double b, double step, auto&& osc) {
    if (!(b > a)) return;
    const auto n = static_cast<std::size_t>(std::ceil((b - a) / step));
    const double h = (b - a) / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double x = a + (static_cast<double>(k) + 0.5) * h;
      add(x, h, osc(x));
    }
  };
  const auto exact = [&](double x) { return std::pow(std::sin(ma * x), 4) * std::pow(std::sin(mb * x), 4); };
  // Both factors resolved (step 0.1/m_b) up to 20/m_b; between 20/m_b and
  // 20/m_a the fast factor sin⁴(m_b x) is resolved too when m_b ≤ 8·m_a,
  // else replaced by its mean 3/8; past 20/m_a both by the mean of their
  // product, on a geometric grid (the rest of the integrand is smooth).
  const double xa = std::min(x_top, 20.0 / mb), xb = std::min(x_top, 20.0 / ma);
  midpoints(x_low, xa, 0.1 / mb, exact);
  if (mb <= 8 * ma)
    midpoints(xa, xb, 0.1 / mb, exact);
  else
    midpoints(xa, xb, 0.1 / ma, [&](double x) { return std::pow(std::sin(ma * x), 4) * 0.375; });
  if (xb < x_top) {
    const double mean = mean_product(mb / ma);
    const double ratio = 1.02;
    const auto n = static_cast<std::size_t>(std::ceil(std::log(x_top / xb) / std::log(ratio)));
    const double r = std::pow(x_top / xb, 1.0 / static_cast<double>(n));
    double x0 = xb;
    for (std::size_t k = 0; k < n; ++k) {
      const double x1 = x0 * r;
      add(std::sqrt(x0 * x1), x1 - x0, mean);
      x0 = x1;
    }
  }
  return q;
}

double quadrature_value(const PairQuadrature& q, const Coefficients& c) {
  double s = 0;
  for (std::size_t n = 0; n < q.weight.size(); ++n) {
    double psd = 0;
    for (std::size_t k = 0; k < K; ++k) psd += c[k] * q.psd[n][k];
    s += q.weight[n] * psd * psd;
  }
  return s;
}

struct Solution {
  Coefficients c{};
  std::array<bool, K> kept{};
  double chi2 = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd covariance;  // of the kept coefficients, in kept order
};

// min (v − A c)ᵀ Σ⁻¹ (v − A c), c ≥ 0, with L Lᵀ = Σ: the best feasible
// unconstrained solution over the subsets of at most `points` terms.
Solution nnls_gls(const Eigen::MatrixXd& a, const Eigen::VectorXd& v, const Eigen::LLT<Eigen::MatrixXd>& llt) {
  const Eigen::MatrixXd aw = llt.matrixL().solve(a);
  const Eigen::VectorXd vw = llt.matrixL().solve(v);
  Solution best;
  for (unsigned mask = 1; mask < (1u << K); ++mask) {
    std::vector<Eigen::Index> cols;
    for (std::size_t k = 0; k < K; ++k)
      if (mask & (1u << k)) cols.push_back(static_cast<Eigen::Index>(k));
    if (static_cast<Eigen::Index>(cols.size()) > a.rows()) continue;
    Eigen::MatrixXd sub(aw.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t j = 0; j < cols.size(); ++j) sub.col(static_cast<Eigen::Index>(j)) = aw.col(cols[j]);
    const Eigen::VectorXd norm = sub.colwise().norm().transpose();
    if ((norm.array() <= 0).any()) continue;
    for (Eigen::Index j = 0; j < sub.cols(); ++j) sub.col(j) /= norm(j);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(sub);
    if (qr.rank() < sub.cols()) continue;
    const Eigen::VectorXd x = qr.solve(vw).cwiseQuotient(norm);
    if ((x.array() <= 0).any()) continue;
    Eigen::VectorXd r = vw;
    for (std::size_t j = 0; j < cols.size(); ++j) r -= aw.col(cols[j]) * x(static_cast<Eigen::Index>(j));
    const double chi2 = r.squaredNorm();
    // Ties (a term at no cost) go to the fewer terms.
    if (chi2 < best.chi2 * (1 - 1e-12)) {
      best = {};
      best.chi2 = chi2;
      for (std::size_t j = 0; j < cols.size(); ++j) {
        best.c[static_cast<std::size_t>(cols[j])] = x(static_cast<Eigen::Index>(j));
        best.kept[static_cast<std::size_t>(cols[j])] = true;
      }
      // (Aᵀ Σ⁻¹ A)⁻¹ = (subᵀ sub)⁻¹ rescaled by the column norms.
      const Eigen::MatrixXd info = sub.transpose() * sub;
      const Eigen::MatrixXd inv = info.inverse();
      best.covariance = inv.array() / (norm * norm.transpose()).array();
    }
  }
  return best;
}

}  // namespace

std::string_view symbol(NoiseTerm t) noexcept {
  constexpr std::array<std::string_view, K> s{"Q", "N", "B", "K", "R"};
  return s[static_cast<std::size_t>(t)];
}

std::string_view name(NoiseTerm t) noexcept {
  constexpr std::array<std::string_view, K> s{"quantization", "angle_random_walk", "bias_instability",
                                              "rate_random_walk", "rate_ramp"};
  return s[static_cast<std::size_t>(t)];
}

double log_slope(NoiseTerm t) noexcept {
  constexpr std::array<double, K> s{-1.0, -0.5, 0.0, 0.5, 1.0};
  return s[static_cast<std::size_t>(t)];
}

double unit_allan_variance(NoiseTerm t, double tau_s) noexcept {
  switch (t) {
    case NoiseTerm::quantization: return 3.0 / (tau_s * tau_s);
    case NoiseTerm::angle_random_walk: return 1.0 / tau_s;
    case NoiseTerm::bias_instability: return 2.0 * std::numbers::ln2 / pi;
    case NoiseTerm::rate_random_walk: return tau_s / 3.0;
    case NoiseTerm::rate_ramp: return tau_s * tau_s / 2.0;
  }
  return 0;
}

double model_allan_variance(const Coefficients& c, double tau_s) noexcept {
  double v = 0;
  for (std::size_t k = 0; k < K; ++k) v += c[k] * unit_allan_variance(noise_terms[k], tau_s);
  return v;
}

CurveMinimum curve_minimum(const DeviationResult& allan) {
  CurveMinimum m;
  m.sigma = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < allan.deviation.size(); ++i)
    if (allan.deviation[i] < m.sigma) m = {allan.deviation[i], allan.tau_s[i], i};
  return m;
}

namespace {

// The Cholesky factor of the points' covariance. A correlation matrix from
// quadrature can lose definiteness by rounding when neighbours are nearly
// fully correlated: shrunk towards its diagonal until it factors.
Eigen::LLT<Eigen::MatrixXd> definite_cholesky(const Eigen::MatrixXd& cov) {
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  for (double shrink = 1e-9; llt.info() != Eigen::Success && shrink < 1; shrink *= 10) {
    Eigen::MatrixXd c2 = cov;
    c2.diagonal() *= 1 + shrink;
    llt.compute(c2);
  }
  if (llt.info() != Eigen::Success) {
    Eigen::MatrixXd c2 = Eigen::MatrixXd(cov.diagonal().asDiagonal());
    llt.compute(c2);
  }
  return llt;
}

// The fitted terms as the result reports them: value with its interval at
// options.confidence, the τ range each dominates, and the N–K correlation.
void describe_terms(NoiseModelFit& fit, const Solution& sol, const std::vector<double>& tau_s,
                    const NoiseModelFitOptions& options) {
  const std::size_t n = tau_s.size();
  const boost::math::normal normal;
  const double zq = boost::math::quantile(normal, 0.5 + options.confidence / 2);
  fit.chi2 = sol.chi2;
  std::size_t kept = 0, kept_index = 0;
  std::array<Eigen::Index, K> pos{};
  for (std::size_t k = 0; k < K; ++k)
    if (sol.kept[k]) pos[k] = static_cast<Eigen::Index>(kept_index++), ++kept;
  fit.dof = n > kept ? n - kept : 0;
  fit.model_deviation.resize(n);
  for (std::size_t i = 0; i < n; ++i) fit.model_deviation[i] = std::sqrt(model_allan_variance(sol.c, tau_s[i]));
  for (std::size_t k = 0; k < K; ++k) {
    FittedNoiseTerm& t = fit.terms[k];
    if (!sol.kept[k]) continue;
    t.fitted = true;
    t.coefficient = sol.c[k];
    t.coefficient_sd = std::sqrt(std::max(0.0, sol.covariance(pos[k], pos[k])));
    t.value = std::sqrt(t.coefficient);
    t.low = std::sqrt(std::max(0.0, t.coefficient - zq * t.coefficient_sd));
    t.high = std::sqrt(t.coefficient + zq * t.coefficient_sd);
    for (std::size_t i = 0; i < n; ++i) {
      const double share = sol.c[k] * unit_allan_variance(noise_terms[k], tau_s[i]) /
                           model_allan_variance(sol.c, tau_s[i]);
      if (share < options.support_share) continue;
      if (t.points == 0) t.tau_min_s = tau_s[i];
      t.tau_max_s = tau_s[i];
      ++t.points;
    }
  }
  const std::size_t in = 1, ik = 3;
  if (sol.kept[in] && sol.kept[ik]) {
    const double cnk = sol.covariance(pos[in], pos[ik]);
    const double d = std::sqrt(sol.covariance(pos[in], pos[in]) * sol.covariance(pos[ik], pos[ik]));
    fit.correlation_n_k = d > 0 ? cnk / d : 0;
  }
}

}  // namespace

NoiseModelFit fit_noise_model(const DeviationResult& allan, std::size_t n_samples, const NoiseModelFitOptions& options) {
  const std::size_t n = allan.tau_s.size();
  if (n < 2 || allan.deviation.size() != n || allan.m.size() != n)
    throw DataError("fit_noise_model: needs at least 2 curve points");
  for (std::size_t i = 0; i < n; ++i)
    if (!(allan.deviation[i] > 0) || !(allan.tau_s[i] > 0) || !std::isfinite(allan.deviation[i]))
      throw DataError("fit_noise_model: every σ and τ must be positive and finite");
  if (!(options.confidence > 0 && options.confidence < 1))
    throw RequestError("fit_noise_model: confidence must be in (0, 1)");
  const double tau0 = allan.tau0_s;
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd a(rows, static_cast<Eigen::Index>(K));
  Eigen::VectorXd v(rows);
  for (std::size_t i = 0; i < n; ++i) {
    v(static_cast<Eigen::Index>(i)) = allan.deviation[i] * allan.deviation[i];
    for (std::size_t k = 0; k < K; ++k)
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = unit_allan_variance(noise_terms[k], allan.tau_s[i]);
  }
  // The quadratures depend on the grid only: built once.
  std::vector<PairQuadrature> quad(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) quad[i * n + j] = pair_quadrature(allan.m[i], allan.m[j], n_samples, tau0);
  const VarianceKind kind = variance_kind(allan.statistic == Statistic::adev ? Statistic::adev : Statistic::oadev);

  NoiseModelFit fit;
  fit.confidence = options.confidence;
  fit.tau_s = allan.tau_s;
  fit.measured_deviation = allan.deviation;
  fit.edf.assign(n, 0);
  fit.dominant.assign(n, NoiseTerm::angle_random_walk);
  // The first weights come from the curve itself, every point taken as
  // white rate noise; afterwards from the fitted model.
  std::vector<double> model(v.data(), v.data() + n);
  Coefficients shape{};  // PSD mixture for the correlations: start with white noise
  shape[1] = 1;
  Solution sol;
  const auto edf_of = [&](int alpha, std::size_t m) {
    try {
      return equivalent_dof(kind, alpha, m, n_samples + 1);
    } catch (const Error&) {
      return 1.0;  // (a τ past the record's reach, a noise without an edf here: one degree of freedom at most)
    }
  };
  for (int pass = 0; pass < std::max(1, options.iterations); ++pass) {
    Eigen::MatrixXd cov(rows, rows);
    std::vector<double> sd(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Dominant term at τ_i under the current model (white noise first).
      std::size_t dom = 1;
      if (pass > 0) {
        double top = -1;
        for (std::size_t k = 0; k < K; ++k) {
          const double share = sol.c[k] * unit_allan_variance(noise_terms[k], allan.tau_s[i]);
          if (share > top) top = share, dom = k;
        }
      }
      fit.dominant[i] = noise_terms[dom];
      fit.edf[i] = edf_of(term_alpha[dom], allan.m[i]);
      sd[i] = std::sqrt(2.0 / fit.edf[i]) * model[i];
    }
    std::vector<double> diag(n);
    for (std::size_t i = 0; i < n; ++i) diag[i] = quadrature_value(quad[i * n + i], shape);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i; j < n; ++j) {
        const double rho =
            i == j ? 1.0 : std::clamp(quadrature_value(quad[i * n + j], shape) / std::sqrt(diag[i] * diag[j]), -1.0, 1.0);
        const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
        cov(ii, jj) = cov(jj, ii) = rho * sd[i] * sd[j];
      }
    const Solution next = nnls_gls(a, v, definite_cholesky(cov));
    if (!std::isfinite(next.chi2)) break;  // (no feasible subset: σ² all but zero)
    const bool same = pass > 0 && next.kept == sol.kept &&
                      [&] {
                        for (std::size_t k = 0; k < K; ++k)
                          if (std::abs(next.c[k] - sol.c[k]) > 1e-6 * std::abs(sol.c[k])) return false;
                        return true;
                      }();
    sol = next;
    fit.iterations = pass + 1;
    for (std::size_t i = 0; i < n; ++i) model[i] = model_allan_variance(sol.c, allan.tau_s[i]);
    shape = sol.c;
    if (same) break;
  }

  describe_terms(fit, sol, allan.tau_s, options);
  return fit;
}

double record_needed_for_rate_random_walk_s(const NoiseModelFit& fit, double k_u_per_rts, double support_share) {
  if (!(k_u_per_rts > 0)) return std::numeric_limits<double>::infinity();
  Coefficients rest{};
  for (std::size_t k = 0; k < K; ++k)
    if (noise_terms[k] != NoiseTerm::rate_random_walk && noise_terms[k] != NoiseTerm::rate_ramp)
      rest[k] = fit.terms[k].coefficient;
  // K²τ/3 ≥ share/(1 − share)·rest(τ): the rest falls or stays flat with τ,
  // so the crossover is found by doubling then bisection.
  const double kk = k_u_per_rts * k_u_per_rts;
  const double ratio = support_share / (1 - support_share);
  const auto holds = [&](double tau) { return kk * tau / 3 >= ratio * model_allan_variance(rest, tau); };
  double hi = fit.tau_s.empty() ? 1.0 : fit.tau_s.front();
  int guard = 0;
  while (!holds(hi) && guard++ < 200) hi *= 2;
  double lo = hi / 2;
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(lo * hi);
    (holds(mid) ? hi : lo) = mid;
  }
  return 16 * hi;
}

}  // namespace resotherm::analysis
