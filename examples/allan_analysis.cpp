// Allan analysis of a record: the overlapping Allan deviation with noise
// types, confidence intervals and the IEEE Std 952 noise parameters.
#include <cstdio>
#include <exception>

#include "resotherm/workflow/allan_analysis.hpp"

int main() try {
  using namespace resotherm;
  workflow::AllanRequest request;
  request.source.input = "run_comp.csv";
  request.source.column = "rate_comp";
  request.source.unit = model::RateUnitLabel{core::RateUnit::deg_per_h, {}};
  request.taus = "octave";
  const workflow::AllanAnalysis a = workflow::analyse_allan(request);
  std::fputs(workflow::allan_text(a).c_str(), stdout);
  // The simulator's angle random walk is N = 2.4 °/h·√s (0.04 °/√h).
  const auto& params = a.uncertainty.params;
  if (!params || !params->angle_random_walk_u_rts.found) return 1;
  const double n = params->angle_random_walk_u_rts.value;
  return n > 2.0 && n < 2.8 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "allan_analysis: %s\n", e.what());
  return 1;
}
