#include "resotherm/fit/least_squares.hpp"

#include "resotherm/core/binomial.hpp"
#include "resotherm/core/polynomial.hpp"

#include <Eigen/Dense>
#include <fmt/core.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

namespace resotherm::fit {
namespace {

using Real = long double;  // change of basis, residuals and sums (64-bit mantissa on x86)
using MatrixR = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
using VectorR = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The problem in the well-conditioned basis and the way back to plain units:
// plain coefficients b = y_scale · to_plain · a, a the scaled-basis solution.
struct ScaledProblem {
  Eigen::MatrixXd z;  // n × p scaled design
  MatrixR to_plain;   // p × p
  double y_scale = 1.0;
  // ŷ (in units of y/y_scale) for scaled coefficients a, with the scaled
  // basis evaluated in long double from the original x (not the rounded z).
  std::function<void(const VectorR& a, VectorR& y_hat)> predict;
  // Zᵀ·r for a long-double vector r, with the same exactly evaluated basis.
  std::function<void(const VectorR& r, VectorR& out)> transpose_times;
};

FitResult failure(FitStatus status, std::string message, std::size_t n, std::size_t p) {
  FitResult r;
  r.status = status;
  r.message = std::move(message);
  r.points = n;
  r.parameters = p;
  return r;
}

// Smallest power of two ≥ v (v > 0); 1 for v == 0. Dividing by it is exact.
double power_of_two_at_least(double v) {
  if (!(v > 0.0)) return 1.0;
  int e = 0;
  const double m = std::frexp(v, &e);  // v = m·2^e, m ∈ [0.5, 1)
  return std::ldexp(1.0, m == 0.5 ? e - 1 : e);
}

bool all_finite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

struct Range {
  double centre = 0.0;  // mid-range, or 0 when not centring
  double scale = 1.0;   // power of two ≥ max |x − centre|
};

Range range_of(std::span<const double> x, bool centre) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  Range r;
  if (centre) {
    r.centre = *lo + 0.5 * (*hi - *lo);
    r.scale = power_of_two_at_least(std::max(*hi - r.centre, r.centre - *lo));
  } else {
    r.scale = power_of_two_at_least(std::max(std::fabs(*lo), std::fabs(*hi)));
  }
  return r;
}

// Number of distinct values, counting no further than `limit` (O(n·limit),
// no sort: a polynomial only needs to know whether it has order + 1).
std::size_t distinct_count(std::span<const double> x, std::size_t limit) {
  std::vector<double> seen;
  for (double v : x) {
    if (std::find(seen.begin(), seen.end(), v) == seen.end()) {
      seen.push_back(v);
      if (seen.size() >= limit) break;
    }
  }
  return seen.size();
}

// Solves the scaled problem, maps it back and adds the statistics.
FitResult solve(const ScaledProblem& sp, std::span<const double> y, const FitOptions& options,
                const std::function<std::string(std::size_t)>& column_name) {
  const auto n = static_cast<Eigen::Index>(sp.z.rows());
  const auto p = static_cast<Eigen::Index>(sp.z.cols());
  FitResult r;
  r.points = static_cast<std::size_t>(n);
  r.parameters = static_cast<std::size_t>(p);

  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(n, p);
  qr.setThreshold(options.rank_tolerance);  // |R_kk| ≤ tol·|R_00| counts as zero
  qr.compute(sp.z);
  r.rank = static_cast<std::size_t>(qr.rank());
  if (qr.rank() < p) {
    r.status = FitStatus::rank_deficient;
    std::string names;
    for (Eigen::Index k = qr.rank(); k < p; ++k) {
      const auto col = static_cast<std::size_t>(qr.colsPermutation().indices()(k));
      r.dependent_columns.push_back(col);
      names += fmt::format("{}{}", names.empty() ? "" : ", ", column_name(col));
    }
    r.message = fmt::format("rank deficient: rank {} of {} coefficients; {} depend{} on the other columns", r.rank, p,
                            names, p - qr.rank() == 1 ? "s" : "");
    return r;
  }

  const auto y_scale = static_cast<Real>(sp.y_scale);
  VectorR y_r(n);  // y / y_scale, exact
  for (Eigen::Index i = 0; i < n; ++i) y_r(i) = static_cast<Real>(y[static_cast<std::size_t>(i)]) / y_scale;

  // Scaled solution, then iterative refinement of the augmented system
  //   r + Z·a = y,  Zᵀ·r = 0
  // (Björck 1967; Björck, Numerical Methods for Least Squares Problems §2.9):
  // both residuals in long double with the scaled basis evaluated exactly
  // from x (not the rounded z), the corrections through the same QR. Unlike
  // refining a alone against y − Z·a, this also converges when the residual
  // is large (Wampler4/5) and undoes the rounding of z to double.
  Eigen::VectorXd rhs = y_r.cast<double>();
  VectorR a = qr.solve(rhs).cast<Real>();
  VectorR y_hat(n);
  VectorR res(n);
  sp.predict(a, y_hat);
  res = y_r - y_hat;
  if (options.refinement_steps > 0) {
    const auto r_factor = qr.matrixR().topLeftCorner(p, p).template triangularView<Eigen::Upper>();
    const auto& perm = qr.colsPermutation();
    VectorR zt_r(p);
    for (int step = 0; step < options.refinement_steps; ++step) {
      // y_hat = Z·a for the current a.
      const Eigen::VectorXd f = (y_r - res - y_hat).cast<double>();  // first block residual
      sp.transpose_times(res, zt_r);
      const Eigen::VectorXd g = (perm.transpose() * (-zt_r)).cast<double>();  // second block, permuted
      // With Z·P = Q·R: h = R⁻ᵀ·g, d = Qᵀ·f, δa = P·R⁻¹·(d₁ − h), δr = Q·[h; d₂].
      const Eigen::VectorXd h = r_factor.transpose().solve(g);
      Eigen::VectorXd d = qr.householderQ().transpose() * f;
      const Eigen::VectorXd da = perm * r_factor.solve(d.head(p) - h).eval();
      d.head(p) = h;
      const Eigen::VectorXd dr = qr.householderQ() * d;
      a += da.cast<Real>();
      res += dr.cast<Real>();
      sp.predict(a, y_hat);
    }
    res = y_r - y_hat;  // reported residual: recomputed from the refined a
  }
  res *= y_scale;
  y_r *= y_scale;
  const VectorR b = y_scale * (sp.to_plain * a);

  const Real rss = res.squaredNorm();
  Real tss = 0;
  if (options.intercept) {
    const Real mean = y_r.mean();
    tss = (y_r.array() - mean).square().sum();
  } else {
    tss = y_r.squaredNorm();
  }
  const auto dof = n - p;
  const Real sd = dof > 0 ? std::sqrt(rss / static_cast<Real>(dof)) : static_cast<Real>(nan);

  // se_j = s·‖row j of T·P·R⁻¹‖ (T in y units: the y scale cancels against s).
  const MatrixR rr = qr.matrixR().topLeftCorner(p, p).template triangularView<Eigen::Upper>().toDenseMatrix().cast<Real>();
  const MatrixR r_inv = rr.triangularView<Eigen::Upper>().solve(MatrixR::Identity(p, p));
  const MatrixR m = sp.to_plain * (qr.colsPermutation() * r_inv);

  r.coefficients.resize(static_cast<std::size_t>(p));
  r.std_errors.resize(static_cast<std::size_t>(p));
  for (Eigen::Index j = 0; j < p; ++j) {
    r.coefficients[static_cast<std::size_t>(j)] = static_cast<double>(b(j));
    r.std_errors[static_cast<std::size_t>(j)] = static_cast<double>(sd * m.row(j).norm());
  }
  const MatrixR cov = (sd * sd) * (m * m.transpose());
  r.covariance.assign(static_cast<std::size_t>(p), std::vector<double>(static_cast<std::size_t>(p)));
  for (Eigen::Index j = 0; j < p; ++j)
    for (Eigen::Index k = 0; k < p; ++k)
      r.covariance[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] = static_cast<double>(cov(j, k));
  r.residuals.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) r.residuals[static_cast<std::size_t>(i)] = static_cast<double>(res(i));

  // h_ii = ‖row i of Z·P·R⁻¹‖² (= the thin Q's row; basis-independent),
  // row by row so no n × p matrix is formed.
  const Eigen::MatrixXd pr_inv = (qr.colsPermutation() * r_inv).cast<double>();
  r.leverages.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    r.leverages[static_cast<std::size_t>(i)] = (sp.z.row(i) * pr_inv).squaredNorm();

  r.residual_sd = static_cast<double>(sd);
  r.r_squared = tss > 0 ? static_cast<double>(1 - rss / tss) : nan;
  r.status = FitStatus::ok;
  return r;
}

std::string power_name(std::size_t k) {
  if (k == 0) return "the constant";
  if (k == 1) return "x";
  return fmt::format("x^{}", k);
}

}  // namespace

FitResult fit_polynomial(std::span<const double> x, std::span<const double> y, int order,
                         const FitOptions& options) {
  const std::size_t n = x.size();
  const int first = options.intercept ? 0 : 1;
  if (order < first)
    return failure(
        FitStatus::bad_input,
        fmt::format("polynomial order {} is below {}{}", order, first, options.intercept ? "" : " (no intercept)"), n,
        0);
  const auto p = static_cast<std::size_t>(order - first + 1);
  if (y.size() != n) return failure(FitStatus::bad_input, fmt::format("x has {} values, y {}", n, y.size()), n, p);
  if (!all_finite(x) || !all_finite(y))
    return failure(FitStatus::bad_input, "non-finite value in x or y", n, p);
  if (n < p)
    return failure(FitStatus::too_few_points,
                   fmt::format("{} points cannot determine {} coefficients (order {})", n, p, order), n, p);
  // With an intercept order k needs k+1 distinct x; without one, k distinct non-zero x.
  if (const std::size_t distinct = distinct_count(x, p); distinct < p) {
    FitResult r = failure(
        FitStatus::rank_deficient,
        fmt::format("rank deficient: order {} needs {} distinct x values, the data has {}", order, p, distinct), n, p);
    r.rank = distinct;
    return r;
  }

  const Range range = range_of(x, options.intercept);
  const auto c = static_cast<Real>(range.centre);
  const auto s = static_cast<Real>(range.scale);
  ScaledProblem sp;
  sp.y_scale = range_of(y, false).scale;
  sp.z.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p));
  for (std::size_t i = 0; i < n; ++i) {
    const Real u = (static_cast<Real>(x[i]) - c) / s;
    Real power = first == 0 ? Real{1} : u;
    for (std::size_t j = 0; j < p; ++j) {
      sp.z(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = static_cast<double>(power);
      power *= u;
    }
  }
  // ((x − c)/s)^k = s^−k · Σ_j C(k, j)·(−c)^(k−j)·x^j  (binomial expansion).
  sp.to_plain = MatrixR::Zero(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  for (int k = first; k <= order; ++k) {
    const Real s_k = std::pow(s, static_cast<Real>(-k));
    for (int j = first; j <= k; ++j)
      sp.to_plain(j - first, k - first) = core::binomial<Real>(k, j) * std::pow(-c, static_cast<Real>(k - j)) * s_k;
  }
  auto u_ptr = std::make_shared<std::vector<Real>>(n);
  for (std::size_t i = 0; i < n; ++i) (*u_ptr)[i] = (static_cast<Real>(x[i]) - c) / s;
  sp.predict = [u_ptr, order, first](const VectorR& a, VectorR& y_hat) {
    const std::vector<Real>& u = *u_ptr;
    for (std::size_t i = 0; i < u.size(); ++i) {
      Real acc = 0;
      for (int k = order; k >= first; --k) acc = acc * u[i] + a(k - first);
      y_hat(static_cast<Eigen::Index>(i)) = first == 0 ? acc : acc * u[i];
    }
  };
  sp.transpose_times = [u_ptr, order, first](const VectorR& r, VectorR& out) {
    const std::vector<Real>& u = *u_ptr;
    out.setZero();
    for (std::size_t i = 0; i < u.size(); ++i) {
      Real power = first == 0 ? Real{1} : u[i];
      for (int k = first; k <= order; ++k) {
        out(k - first) += power * r(static_cast<Eigen::Index>(i));
        power *= u[i];
      }
    }
  };
  return solve(sp, y, options,
               [first](std::size_t col) { return power_name(col + static_cast<std::size_t>(first)); });
}

FitResult fit_linear(const std::vector<std::span<const double>>& xs, std::span<const double> y,
                     const FitOptions& options) {
  const std::size_t n = y.size();
  const std::size_t m = xs.size();
  const std::size_t first = options.intercept ? 1 : 0;
  const std::size_t p = m + first;
  if (m == 0) return failure(FitStatus::bad_input, "no regressor", n, p);
  for (std::size_t j = 0; j < m; ++j) {
    if (xs[j].size() != n)
      return failure(FitStatus::bad_input, fmt::format("regressor {} has {} values, y {}", j + 1, xs[j].size(), n), n,
                     p);
    if (!all_finite(xs[j])) return failure(FitStatus::bad_input, "non-finite value in a regressor", n, p);
  }
  if (!all_finite(y)) return failure(FitStatus::bad_input, "non-finite value in y", n, p);
  if (n < p)
    return failure(FitStatus::too_few_points, fmt::format("{} points cannot determine {} coefficients", n, p), n, p);

  ScaledProblem sp;
  sp.y_scale = range_of(y, false).scale;
  sp.z.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p));
  sp.to_plain = MatrixR::Zero(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  if (first == 1) {
    sp.z.col(0).setOnes();
    sp.to_plain(0, 0) = 1;
  }
  std::vector<Range> ranges;
  for (std::size_t j = 0; j < m; ++j) {
    const Range range = ranges.emplace_back(range_of(xs[j], options.intercept));
    const auto c = static_cast<Real>(range.centre);
    const auto s = static_cast<Real>(range.scale);
    const auto col = static_cast<Eigen::Index>(j + first);
    for (std::size_t i = 0; i < n; ++i)
      sp.z(static_cast<Eigen::Index>(i), col) = static_cast<double>((static_cast<Real>(xs[j][i]) - c) / s);
    // (x − c)/s contributes 1/s to its own coefficient and −c/s to the intercept.
    sp.to_plain(col, col) = 1 / s;
    if (first == 1) sp.to_plain(0, col) = -c / s;
  }
  sp.predict = [&xs, ranges, first](const VectorR& a, VectorR& y_hat) {
    const auto n_rows = y_hat.size();
    y_hat.setConstant(first == 1 ? a(0) : Real{0});
    for (std::size_t j = 0; j < xs.size(); ++j) {
      const Real aj = a(static_cast<Eigen::Index>(j + first));
      const auto c = static_cast<Real>(ranges[j].centre);
      const auto s = static_cast<Real>(ranges[j].scale);
      for (Eigen::Index i = 0; i < n_rows; ++i)
        y_hat(i) += aj * ((static_cast<Real>(xs[j][static_cast<std::size_t>(i)]) - c) / s);
    }
  };
  sp.transpose_times = [&xs, ranges, first](const VectorR& r, VectorR& out) {
    const auto n_rows = r.size();
    if (first == 1) out(0) = r.sum();
    for (std::size_t j = 0; j < xs.size(); ++j) {
      const auto c = static_cast<Real>(ranges[j].centre);
      const auto s = static_cast<Real>(ranges[j].scale);
      Real acc = 0;
      for (Eigen::Index i = 0; i < n_rows; ++i)
        acc += r(i) * ((static_cast<Real>(xs[j][static_cast<std::size_t>(i)]) - c) / s);
      out(static_cast<Eigen::Index>(j + first)) = acc;
    }
  };
  return solve(sp, y, options, [first](std::size_t col) {
    return col < first ? std::string("the intercept") : fmt::format("regressor {}", col - first + 1);
  });
}

FitResult fit_design(const std::vector<std::vector<double>>& columns, std::span<const double> y,
                     std::span<const double> to_plain, const FitOptions& options) {
  const std::size_t n = y.size();
  const std::size_t p = columns.size();
  if (p == 0) return failure(FitStatus::bad_input, "no column in the design", n, p);
  if (!to_plain.empty() && to_plain.size() != p * p)
    return failure(FitStatus::bad_input, fmt::format("to_plain has {} entries, not {}", to_plain.size(), p * p), n, p);
  for (std::size_t j = 0; j < p; ++j) {
    if (columns[j].size() != n)
      return failure(FitStatus::bad_input, fmt::format("column {} has {} values, y {}", j + 1, columns[j].size(), n), n,
                     p);
    if (!all_finite(columns[j])) return failure(FitStatus::bad_input, "non-finite value in a column", n, p);
  }
  if (!all_finite(y)) return failure(FitStatus::bad_input, "non-finite value in y", n, p);
  if (n < p)
    return failure(FitStatus::too_few_points, fmt::format("{} points cannot determine {} coefficients", n, p), n, p);

  ScaledProblem sp;
  sp.y_scale = range_of(y, false).scale;
  const auto rows = static_cast<Eigen::Index>(n), cols = static_cast<Eigen::Index>(p);
  sp.z.resize(rows, cols);
  MatrixR plain = MatrixR::Identity(cols, cols);
  if (!to_plain.empty())
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index k = 0; k < cols; ++k) plain(j, k) = to_plain[static_cast<std::size_t>(j * cols + k)];
  VectorR inv_scale(cols);
  for (std::size_t j = 0; j < p; ++j) {
    const double scale = range_of(columns[j], false).scale;  // a power of two: z is exact
    inv_scale(static_cast<Eigen::Index>(j)) = 1 / static_cast<Real>(scale);
    for (std::size_t i = 0; i < n; ++i)
      sp.z(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = columns[j][i] / scale;
  }
  sp.to_plain = plain * inv_scale.asDiagonal();
  // z holds the scaled design exactly, so the refinement reads it.
  const Eigen::MatrixXd& z = sp.z;
  sp.predict = [&z](const VectorR& a, VectorR& y_hat) { y_hat = z.cast<Real>() * a; };
  sp.transpose_times = [&z](const VectorR& r, VectorR& out) { out = z.cast<Real>().transpose() * r; };
  return solve(sp, y, options, [](std::size_t col) { return fmt::format("column {}", col + 1); });
}

double evaluate_polynomial(std::span<const double> coefficients, double x) noexcept {
  return core::evaluate_polynomial(coefficients.data(), coefficients.size(), x);
}

}  // namespace resotherm::fit
