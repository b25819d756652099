// workflow::run_calibration: a simulated chamber log in, the typed model out,
// scored against the simulator's truth; and the model survives MODEL.json.
#include "resotherm/workflow/calibrate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "resotherm/io/file_digest.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/workflow/compensate.hpp"
#include "resotherm/workflow/simulation.hpp"
#include "resotherm/workflow/stability.hpp"
#include "support/cli.hpp"

namespace {

using namespace resotherm;

TEST(Calibrate, ChamberLogGivesTheModelWithItsQualityAndProvenance) {
  const auto dir = test::scratch_dir();
  const std::string log = (dir / "chamber.csv").string();
  workflow::write_simulation(*sim::find_scenario("paper-chamber"), 1, log);
  workflow::CalibrateArgs request;
  request.input = log;
  request.unit_id = "SN-7";
  const workflow::CalibrateRun run = workflow::run_calibration(request);
  const model::GyroModel& m = run.model;
  ASSERT_EQ(m.axes.size(), 1u);
  const model::AxisModel& a = m.axis();
  // Simulator truth (docs/simulator.md): df/dT = 0.0535 Hz/°C about 20 °C.
  EXPECT_NEAR(a.thermometer.k_hz_per_c, 0.0535, 0.0535 * 0.01);
  EXPECT_EQ(a.bias.coefficients.size(), static_cast<std::size_t>(a.bias.order + 1));
  EXPECT_EQ(a.bias.std_errors.size(), a.bias.coefficients.size());
  EXPECT_TRUE(std::isfinite(a.thermometer.k_std_error_hz_per_c));
  EXPECT_TRUE(std::isfinite(a.bias.residual_sd));
  EXPECT_EQ(a.points.size(), run.points.size());
  EXPECT_EQ(m.method, "plateaus");
  EXPECT_EQ(m.units.rate.unit, resotherm::core::RateUnit::deg_per_h);
  EXPECT_EQ(m.provenance.unit_id, "SN-7");
  EXPECT_EQ(m.provenance.date.size(), 20u);  // 2026-12-15T16:00:00Z
  EXPECT_EQ(m.provenance.input_sha256, io::sha256_hex_of_file(log));
  EXPECT_EQ(m.provenance.input_sha256.size(), 64u);
  ASSERT_TRUE(m.plateaus);
  EXPECT_EQ(m.plateaus->holds.size(), run.plateaus.holds.size());

  const model::GyroModel back = io::model_from_json(io::model_to_json(m), "model.json");
  EXPECT_EQ(io::model_to_json(back), io::model_to_json(m));  // a fixed point: nothing lost or invented
}

TEST(Calibrate, ABadOrderIsADataErrorNamingTheFile) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "points.csv", "chamber_temp_c,freq_hz,rate_dph\n0,3837,1\n20,3838,2\n");
  workflow::CalibrateArgs request;
  request.input = (dir / "points.csv").string();
  request.bias_order = 3;
  try {
    workflow::run_calibration(request);
    FAIL() << "an order-3 bias from 2 points was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("points.csv"), std::string::npos) << e.what();
  }
}

}  // namespace

// The stability after compensation a calibration records is what the
// commands give on the same log: compensate it with the model, then the
// bias stability of the compensated column at τ = 10 s (GJB 2426A).
TEST(Calibrate, StabilityAfterIsTheCompensatedLogsBiasStability) {
  const auto dir = test::scratch_dir();
  const std::string log = (dir / "chamber.csv").string();
  workflow::write_simulation(*sim::find_scenario("paper-chamber"), 3, log);
  workflow::CalibrateArgs request;
  request.input = log;
  const workflow::CalibrateRun run = workflow::run_calibration(request);
  io::write_model((dir / "model.json").string(), run.model);
  workflow::CompensateRequest comp;
  comp.model_path = (dir / "model.json").string();
  comp.input = log;
  comp.out = (dir / "comp.csv").string();
  workflow::compensate_file(comp);
  const auto stability_of = [](const std::string& path, const std::string& column) {
    workflow::RateSource source;
    source.input = path;
    source.column = column;
    source.time_col = "time_s";
    return workflow::assess_stability(source, 10.0).result.stability;
  };
  const double after = stability_of(comp.out, "rate_comp");
  EXPECT_DOUBLE_EQ(run.stability_tau_s, 10.0);
  EXPECT_NEAR(run.stability_after, after, 1e-9 * after);
  // And it is the thermal bias removed: far below the raw log's.
  EXPECT_LT(run.stability_after, stability_of(log, "rate_dph") / 10);

  // A table of pre-averaged points has no time series: unknown.
  test::write_file(dir / "points.csv", "chamber_temp_c,freq_hz,rate_dph\n0,3837,1\n20,3838,2\n40,3839,4\n");
  request.input = (dir / "points.csv").string();
  request.bias_order = 1;
  EXPECT_TRUE(std::isnan(workflow::run_calibration(request).stability_after));
}
