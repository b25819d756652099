#pragma once
// The structure of a series calibration (bias order, rate term and its τ,
// scale-factor order) by blocked cross-validation over time (internal to
// calib): each of the folds' contiguous blocks is predicted by the fit to the
// others, scored on its cv_window_s means where its thermometer lies inside
// the others' range (an unseen run stays inside the calibrated range).
#include <vector>

#include "binned_log.hpp"
#include "resotherm/calib/series_calibration.hpp"

namespace resotherm::calib::detail {

// The structures tried: every combination of the three lists.
struct Candidates {
  std::vector<int> orders;
  std::vector<int> sf_orders{-1};  // −1: no scale factor
  std::vector<double> taus;        // 0: no rate term
};

struct StructureChoice {
  int order = 0, sf = -1;
  double tau = 0;
  double score = NAN;   // its CV residual (NaN: nothing could be scored)
  bool scored = false;  // false: too few data, the simplest structure
};

// Scores every candidate into `scores` and picks one. The log's windows must
// be made; plain is its cells without a rate term.
StructureChoice select_structure(BinnedLog& log, const CellSet& plain, const Candidates& candidates, double c,
                                 double h, bool few_temperatures, const SeriesOptions& o,
                                 std::vector<StructureScore>& scores);

}  // namespace resotherm::calib::detail
