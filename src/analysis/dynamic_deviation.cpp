#include "resotherm/analysis/dynamic_deviation.hpp"

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/tau_grid.hpp"
#include "resotherm/error.hpp"

namespace resotherm::analysis {

DynamicDeviation dynamic_deviation(Statistic stat, std::span<const double> y, double tau0_s, std::size_t window,
                                   std::size_t step) {
  if (stat != Statistic::adev && stat != Statistic::oadev && stat != Statistic::mdev && stat != Statistic::hdev &&
      stat != Statistic::ohdev)
    throw RequestError("dynamic_deviation: the statistic must be adev, oadev, mdev, hdev or ohdev");
  if (window < 8) throw RequestError("dynamic_deviation: a window needs at least 8 samples");
  if (window > y.size()) throw DataError("dynamic_deviation: the window is longer than the record");
  if (step == 0) throw RequestError("dynamic_deviation: the step must be at least one sample");
  DynamicDeviation d;
  d.statistic = stat;
  d.tau0_s = tau0_s;
  d.window = window;
  d.step = step;
  d.m = averaging_factors(TauSpec{}, stat, window, tau0_s);  // octave, ≤ W/4
  for (std::size_t m : d.m) d.tau_s.push_back(static_cast<double>(m) * tau0_s);
  DeviationOptions options;
  options.threads = 1;  // (windows are short: threads would cost more than they save)
  for (std::size_t start = 0; start + window <= y.size(); start += step) {
    const auto r = deviation(stat, centred_phase(y.subspan(start, window), tau0_s), d.m, options);
    d.t_centre_s.push_back((static_cast<double>(start) + static_cast<double>(window) / 2) * tau0_s);
    d.deviation.push_back(r.deviation);
  }
  return d;
}

}  // namespace resotherm::analysis
