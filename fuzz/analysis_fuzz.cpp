// libFuzzer target: the analysis entry points behind `adev` and `stability`
// on arbitrary finite records. The first bytes choose the statistic, the
// sample interval, the tau grid and the window; the rest are the samples
// (8 bytes each; NaN, infinities and |v| > 1e100 replaced).
// Allowed outcomes: a result, or a resotherm::Error (a DataError or a
// RequestError: the app turns it into a one-line error). A crash, a sanitizer report, another exception or
// a non-finite deviation is a bug. `make fuzz-ci` runs it briefly.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <string>
#include <vector>

#include "resotherm/workflow/allan_analysis.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/tau_grid.hpp"
#include "resotherm/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace resotherm;
  if (size < 4) return 0;
  const analysis::Statistic stats[] = {analysis::Statistic::adev, analysis::Statistic::oadev,
                                       analysis::Statistic::mdev, analysis::Statistic::hdev,
                                       analysis::Statistic::tdev, analysis::Statistic::ohdev,
                                       analysis::Statistic::pdev, analysis::Statistic::mtie,
                                       analysis::Statistic::tierms, analysis::Statistic::totdev,
                                       analysis::Statistic::mtotdev, analysis::Statistic::ttotdev,
                                       analysis::Statistic::htotdev, analysis::Statistic::theo1};
  const analysis::Statistic stat = stats[data[0] % std::size(stats)];
  const double tau0_s = std::ldexp(1.0, static_cast<int>(data[1] % 64) - 32);  // 2^-32 .. 2^31 s
  const char* grids[] = {"octave", "decade", "dense:3", "all", "1,2,3", "1e300"};
  const std::string grid = grids[data[2] % 6];
  const double window_s = tau0_s * std::ldexp(1.0, static_cast<int>(data[3] % 80) - 8);
  std::vector<double> y;
  for (size_t i = 4; i + 8 <= size && y.size() < 4096; i += 8) {
    double v;
    std::memcpy(&v, data + i, 8);
    // Gyro-like magnitudes: a rate near 1e308 overflows any sum (the
    // commands refuse such deviations; this target looks for crashes).
    if (!std::isfinite(v) || std::abs(v) > 1e100) v = static_cast<double>(data[i]);
    y.push_back(v);
  }
  if (y.empty()) return 0;
  try {
    (void)analysis::bias_stability(y, tau0_s, {.tau_s = window_s});
  } catch (const resotherm::Error&) {
  }
  try {
    const std::vector<std::size_t> m =
        analysis::averaging_factors(analysis::parse_tau_spec(grid), stat, y.size(), tau0_s);
    const analysis::CentredPhase phase = analysis::centred_phase(y, tau0_s);
    const analysis::DeviationResult r = analysis::deviation(stat, phase, m);
    for (double d : r.deviation)
      if (!std::isfinite(d)) std::abort();
    std::vector<analysis::NoiseEstimate> noise = workflow::identify_adev_noise(phase, stat, m);
    (void)workflow::adev_uncertainty(std::move(noise), r, y.size(), 0.683);
  } catch (const resotherm::Error&) {
  }
  return 0;
}
