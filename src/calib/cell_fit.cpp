#include "cell_fit.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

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

// Least squares on the cells: y = Σ aⱼ uʲ [+ d r] [+ 1e-6 Ω Σ bⱼ uʲ],
// u = (x − c)/h, by fit::fit_design (its column scaling, pivoted QR and
// refinement); the u-powers map to plain powers of x.
CellFit fit_cells(const std::vector<BinCell>& cells, int order, bool use_r, int sf_order, double c, double h,
                  bool weighted) {
  CellFit f;
  const std::size_t n = cells.size();
  const int p = order + 1 + (use_r ? 1 : 0) + (sf_order >= 0 ? sf_order + 1 : 0);
  f.params = p;
  if (n <= static_cast<std::size_t>(p)) {
    f.why = fmt::format("{} coefficients need more than {} cells", p, static_cast<int>(n));
    return f;
  }
  std::vector<std::vector<double>> design(static_cast<std::size_t>(p), std::vector<double>(n));
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) {
    const BinCell& cl = cells[i];
    const double u = (cl.x - c) / h;
    const double wt = weighted ? std::sqrt(static_cast<double>(cl.samples)) : 1.0;
    std::size_t col = 0;
    double up = 1;
    for (int j = 0; j <= order; ++j, up *= u) design[col++][i] = wt * up;
    if (use_r) design[col++][i] = wt * cl.temp_rate;
    up = 1;
    if (sf_order >= 0)
      for (int j = 0; j <= sf_order; ++j, up *= u) design[col++][i] = wt * 1e-6 * cl.ref_rate * up;
    y[i] = wt * (cl.rate - cl.ref_rate);
  }
  for (const auto& column : design)
    if (std::all_of(column.begin(), column.end(), [](double v) { return v == 0.0; })) {
      f.why = "a regressor is zero in every cell";
      return f;
    }
  // The u-powers to plain powers: b = M·a.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(p, p);
  m.topLeftCorner(order + 1, order + 1) = power_map(order, c, h);
  int col = order + 1;
  if (use_r) m(col, col) = 1, ++col;
  if (sf_order >= 0) m.block(col, col, sf_order + 1, sf_order + 1) = power_map(sf_order, c, h);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> to_plain = m;
  const fit::FitResult r = fit::fit_design(design, y, {to_plain.data(), static_cast<std::size_t>(p * p)});
  if (r.status == fit::FitStatus::rank_deficient) {
    f.why = "the cells do not determine every coefficient (rank deficient)";
    return f;
  }
  if (!r.ok()) {
    f.why = r.message;
    return f;
  }
  f.coef = Eigen::Map<const Eigen::VectorXd>(r.coefficients.data(), p);
  f.cov.resize(p, p);
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j) f.cov(i, j) = r.covariance[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  for (double e : r.residuals) f.rss += e * e;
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
