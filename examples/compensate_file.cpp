// Compensate a file with the model (eq. (17)): the simulated 6 h static
// test (run.csv) into run_comp.csv, then the bias stability before and after.
#include <cstdio>
#include <exception>

#include "resotherm/sim/scenario.hpp"
#include "resotherm/workflow/compensate.hpp"
#include "resotherm/workflow/simulation.hpp"
#include "resotherm/workflow/stability.hpp"

int main() try {
  using namespace resotherm;
  workflow::write_simulation(*sim::find_scenario("paper-static"), 2, "run.csv");

  workflow::CompensateRequest request;
  request.model_path = "model.json";
  request.input = "run.csv";
  request.out = "run_comp.csv";  // run.csv's columns and rate_comp
  const workflow::CompensateSummary s = workflow::compensate_file(request);
  std::printf("%llu samples compensated, %llu outside the calibrated range\n",
              static_cast<unsigned long long>(s.samples), static_cast<unsigned long long>(s.axes.front().out_of_range));

  workflow::RateSource before;
  before.input = "run_comp.csv";
  before.column = "rate_dph";
  workflow::RateSource after = before;
  after.column = "rate_comp";
  after.unit = model::RateUnitLabel{core::RateUnit::deg_per_h, {}};  // rate_comp's name does not say
  const double b = workflow::assess_stability(before, 10.0).result.stability;
  const double a = workflow::assess_stability(after, 10.0).result.stability;
  std::printf("bias stability (1σ of 10 s averages): %.4g -> %.4g °/h\n", b, a);
  return a < 0.5 * b ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "compensate_file: %s\n", e.what());
  return 1;
}
