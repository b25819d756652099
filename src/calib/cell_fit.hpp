#pragma once
// The least-squares fit of the binned cells of a series calibration (internal
// to calib): y = Σ aⱼ uʲ [+ d r] [+ 1e-6 Ω Σ bⱼ uʲ], u = (x − c)/h, solved by
// fit::fit_design and reported in plain powers of x.
#include <Eigen/Dense>
#include <cstddef>
#include <string>
#include <vector>

#include "resotherm/calib/series_calibration.hpp"

namespace resotherm::calib::detail {

struct CellFit {
  bool ok = false;
  std::string why;
  Eigen::VectorXd coef;  // plain: c0..cm, [d], [s0..s_sf] (ppm)
  Eigen::MatrixXd cov;
  double rss = 0;
  int params = 0;
};

// weighted: each cell's row scaled by √samples (a log at a few temperatures:
// the line through the clusters' means, as a fit to the samples gives).
CellFit fit_cells(const std::vector<BinCell>& cells, int order, bool use_r, int sf_order, double c, double h,
                  bool weighted = false);

// The fitted output at x with thermometer rate r and reference rate ref.
double predict_cell(const CellFit& f, int order, bool use_r, int sf_order, double x, double r, double ref);

// p-value of the F-test of the nested fit lo against hi on n cells.
double f_test_p(const CellFit& lo, const CellFit& hi, std::size_t n);

}  // namespace resotherm::calib::detail
