#pragma once
// The dynamic Allan deviation: σ(τ, t) of the windows of a record, as
// Stable32's DAVAR shows it (L. Galleani, P. Tavella, "The dynamic Allan
// variance", IEEE Trans. UFFC 56(3), 2009): each window of W samples,
// starting every S samples, gets its own curve at the octave factors
// m = 1, 2, 4, … ≤ W/4; a stationary record gives the same curve in every
// window, warm-up or a changing noise shows as a drift along t.
#include <cstddef>
#include <span>
#include <vector>

#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

struct DynamicDeviation {
  Statistic statistic = Statistic::oadev;
  double tau0_s = 1;
  std::size_t window = 0, step = 0;  // samples
  std::vector<std::size_t> m;        // averaging factors, the same in every window
  std::vector<double> tau_s;
  std::vector<double> t_centre_s;    // the windows' centres, s from the first sample
  std::vector<std::vector<double>> deviation;  // [window][τ], the rate's unit
};

// stat: adev, oadev, mdev, hdev or ohdev (RequestError for another, for a
// window of fewer than 8 samples or a step of 0; DataError for a window
// longer than the record).
DynamicDeviation dynamic_deviation(Statistic stat, std::span<const double> y, double tau0_s, std::size_t window,
                                   std::size_t step);

}  // namespace resotherm::analysis
