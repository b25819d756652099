// Calibrate a thermal-chamber log and save the model: the simulated seed
// paper's chamber test (chamber.csv), then model.json.
#include <cstdio>
#include <exception>

#include "resotherm/io/model_json.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/workflow/calibration_summary.hpp"
#include "resotherm/workflow/simulation.hpp"

int main() try {
  using namespace resotherm;
  workflow::write_simulation(*sim::find_scenario("paper-chamber"), 1, "chamber.csv");

  workflow::CalibrateArgs request;
  request.input = "chamber.csv";  // columns time_s, chamber_temp_c, freq_hz, rate_dph
  const workflow::CalibrateRun run = workflow::run_calibration(request);
  io::write_model("model.json", run.model);

  std::fputs(workflow::calibration_summary(run).c_str(), stdout);
  const auto& t = run.model.axis().thermometer;
  std::printf("k = %.6g Hz/°C, f0 = %.10g Hz: model.json written\n", t.k_hz_per_c, t.f0_hz);
  // The simulated resonator's k is 0.0535 Hz/°C (docs/simulator.md).
  return t.k_hz_per_c > 0.052 && t.k_hz_per_c < 0.055 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "calibrate_log: %s\n", e.what());
  return 1;
}
