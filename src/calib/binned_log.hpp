#pragma once
// A series calibration's log binned in the thermometer variable x (internal
// to calib): the cells (fold × bin × direction × table level) that the fits
// read, the held-out windows the cross-validation scores, and the causal
// rate estimate r of x for a time constant τ.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "resotherm/calib/series_calibration.hpp"

namespace resotherm::calib::detail {

// Sums of one cell.
struct CellSums {
  double x = 0, y = 0, r = 0, dur = 0;
  std::size_t m = 0;
};

struct CellSet {
  std::vector<CellSums> acc;  // folds × bins × 3 × levels
  std::vector<double> bin_time;
};

// Consecutive used samples of one fold and one table level without a pause.
struct Window {
  std::size_t begin = 0, end = 0, fold = 0;
  double x = 0, y = 0, ref = 0, r = 0;
  std::size_t m = 0;
};

class BinnedLog {
 public:
  // in: the repaired columns; x: the thermometer variable; use: the samples
  // the fit reads; xmin..xmax their range; max_step_s: a longer step is a
  // pause; noise_sd: per sample, for the cells' standard errors.
  BinnedLog(const SeriesInput& in, const std::vector<double>& x, const std::vector<char>& use, bool table,
            const SeriesOptions& o, double xmin, double xmax, double max_step_s, double noise_sd);

  // The reference rate's levels (one without a table); "" or why the table cannot be read.
  std::string find_levels();

  // The cells of the samples after t_start with r for τ (0: r for the
  // direction only, from the default τ; the cells carry r = 0).
  CellSet build(double tau_s, double t_start);
  // The cells of every fold but `left_out` (folds(): all).
  std::vector<BinCell> cells_of(const CellSet& s, std::size_t left_out) const;
  // Bins holding a cell.
  int bins_in(const std::vector<BinCell>& cells) const;

  // The held-out windows after t_score (once, before the builds with τ > 0).
  void make_windows(double t_score);
  const std::vector<Window>& windows() const { return windows_; }
  // Mean r over each window from the last build with τ > 0.
  std::vector<double> window_rates() const;
  // Mean r over window w for the estimator with τ (recomputes r).
  void estimate_rate(double tau_s);
  double mean_rate(const Window& w) const;

  // The thermometer range each fold's samples cover.
  void fold_ranges(std::vector<double>& lo, std::vector<double>& hi) const;

  double t0() const { return t0_; }
  double duration_s() const { return duration_s_; }
  std::size_t folds() const { return folds_; }
  std::size_t bins() const { return nb_; }
  std::size_t bin_of(double x) const;
  double step_s(std::size_t i) const;

 private:
  std::size_t fold_of(double t) const;

  const SeriesInput& in_;
  const std::vector<double>& x_;
  const std::vector<char>& use_;
  const SeriesOptions& o_;
  const bool table_;
  const std::size_t n_, stride_, nb_, folds_;
  const double t0_, duration_s_, xmin_, w_, max_step_s_, noise_sd_, direction_tau_s_;
  double min_cell_s_ = 0;
  std::vector<double> levels_{0.0};
  std::vector<std::uint8_t> level_of_;  // ≤ 64 levels
  std::vector<std::uint32_t> cell_base_;
  std::vector<Window> windows_;
  std::vector<std::int32_t> win_of_;  // the window of each sample (−1: none), once the windows are made
  std::vector<double> wsum_;          // Σ r over each window, from the last build with τ > 0
  std::vector<double> r_;
};

}  // namespace resotherm::calib::detail
