#include "cell_fit.hpp"

#include <algorithm>
#include <cmath>

#include "format_text.hpp"
#include "resotherm/core/binomial.hpp"
#include "resotherm/fit/f_distribution.hpp"
#include "resotherm/fit/least_squares.hpp"

namespace resotherm::calib::detail {

namespace {

// T[i][j]: coefficient of xⁱ in ((x − c)/h)ʲ, i ≤ j ≤ m.
Eigen::MatrixXd power_map(int m, double c, double h) {
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(m + 1, m + 1);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= j; ++i) t(i, j) = core::binomial(j, i) * std::pow(-c, j - i) / std::pow(h, j);
  return t;
}

}  // namespace

// Ordinary least squares on the cells: y = Σ aⱼ uʲ [+ d r] [+ 1e-6 Ω Σ bⱼ uʲ],
// u = (x − c)/h; columns scaled to unit max, pivoted Householder QR.
// weighted: each cell's row scaled by √samples (a log at a few temperatures:
// the line through the clusters' means, as a fit to the samples gives).
CellFit fit_cells(const std::vector<BinCell>& cells, int order, bool use_r, int sf_order, double c, double h,
                  bool weighted) {
  CellFit f;
  const auto n = static_cast<Eigen::Index>(cells.size());
  const int p = order + 1 + (use_r ? 1 : 0) + (sf_order >= 0 ? sf_order + 1 : 0);
  f.params = p;
  if (n <= p) {
    f.why = format_text("%d coefficients need more than %d cells", p, static_cast<int>(n));
    return f;
  }
  Eigen::MatrixXd a(n, p);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const BinCell& cl = cells[static_cast<std::size_t>(i)];
    const double u = (cl.x - c) / h;
    int col = 0;
    double up = 1;
    for (int j = 0; j <= order; ++j, up *= u) a(i, col++) = up;
    if (use_r) a(i, col++) = cl.temp_rate;
    up = 1;
    if (sf_order >= 0)
      for (int j = 0; j <= sf_order; ++j, up *= u) a(i, col++) = 1e-6 * cl.ref_rate * up;
    y(i) = cl.rate - cl.ref_rate;
    if (weighted) {
      const double wt = std::sqrt(static_cast<double>(cl.samples));
      a.row(i) *= wt, y(i) *= wt;
    }
  }
  Eigen::VectorXd scale(p);
  for (int j = 0; j < p; ++j) {
    scale(j) = a.col(j).cwiseAbs().maxCoeff();
    if (!(scale(j) > 0)) {
      f.why = "a regressor is zero in every cell";
      return f;
    }
    a.col(j) /= scale(j);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-12);
  if (qr.rank() < p) {
    f.why = "the cells do not determine every coefficient (rank deficient)";
    return f;
  }
  const Eigen::VectorXd b = qr.solve(y);
  const Eigen::VectorXd residuals = y - a * b;
  f.rss = residuals.squaredNorm();
  const double s2 = f.rss / static_cast<double>(n - p);
  // (AᵀA)⁻¹ = P R⁻¹ R⁻ᵀ Pᵀ.
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd rinv = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd perm = qr.colsPermutation();
  Eigen::MatrixXd cov = perm * (rinv * rinv.transpose()) * perm.transpose() * s2;
  // Undo the column scaling, then map the u-powers to plain powers.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(p, p);
  m.topLeftCorner(order + 1, order + 1) = power_map(order, c, h);
  int col = order + 1;
  if (use_r) m(col, col) = 1, ++col;
  if (sf_order >= 0) m.block(col, col, sf_order + 1, sf_order + 1) = power_map(sf_order, c, h);
  const Eigen::VectorXd unscaled = b.cwiseQuotient(scale);
  const Eigen::MatrixXd inv_s = scale.cwiseInverse().asDiagonal();
  f.coef = m * unscaled;
  f.cov = m * inv_s * cov * inv_s * m.transpose();
  f.ok = true;
  return f;
}

double predict_cell(const CellFit& f, int order, bool use_r, int sf_order, double x, double r, double ref) {
  double p = 0, xp = 1;
  for (int j = 0; j <= order; ++j, xp *= x) p += f.coef(j) * xp;
  int col = order + 1;
  if (use_r) p += f.coef(col++) * r;
  xp = 1;
  if (sf_order >= 0)
    for (int j = 0; j <= sf_order; ++j, xp *= x) p += 1e-6 * ref * f.coef(col++) * xp;
  return p + ref;
}

double f_test_p(const CellFit& lo, const CellFit& hi, std::size_t n) {
  const double d1 = hi.params - lo.params, d2 = static_cast<double>(n) - hi.params;
  if (d1 <= 0 || d2 <= 0 || !(hi.rss > 0)) return hi.rss < lo.rss ? 0.0 : 1.0;
  return fit::f_upper_tail(((lo.rss - hi.rss) / d1) / (hi.rss / d2), d1, d2);
}

}  // namespace resotherm::calib::detail
