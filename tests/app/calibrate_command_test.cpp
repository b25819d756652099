// resotherm calibrate: MODEL.json contents and the readable summary.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/gyro_generator.hpp"

namespace resotherm::test {
namespace {

// The seed paper's own calibration points, rounded as eqs. (18)–(19) print
// them, as a pre-averaged table: the fit gives the printed model back.
TEST(CalibrateCommand, PreAveragedPointsTable) {
  const auto dir = scratch_dir();
  std::string csv = "chamber_temp_c,freq_hz,rate_dph\n";
  for (int t = -10; t <= 50; t += 10) {
    const double f = 0.0536 * t + 3837.47, q = -0.25 * t * t - 36.92 * t + 1469.5;
    csv += std::to_string(t) + "," + std::to_string(f) + "," + std::to_string(q) + "\n";
  }
  write_file(dir / "points.csv", csv);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "points.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "' --bias-order 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(read_file(dir / "model.json"));
  EXPECT_EQ(m["format"], "resotherm-model");
  EXPECT_EQ(m["version"], 2);
  // std::to_string keeps 6 decimals: 1e-6 Hz of rounding on each point.
  EXPECT_NEAR(m["thermometer"]["k_hz_per_c"].get<double>(), 0.0536, 1e-7);
  EXPECT_NEAR(m["thermometer"]["f0_hz"].get<double>(), 3837.47, 1e-5);
  const auto& c = m["bias"]["coefficients"];
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0].get<double>(), 1469.5, 1e-3);
  EXPECT_NEAR(c[1].get<double>(), -36.92, 1e-4);
  EXPECT_NEAR(c[2].get<double>(), -0.25, 1e-5);
  EXPECT_EQ(m["provenance"]["mode"], "points table");
  EXPECT_EQ(m["method"], "points");
  EXPECT_EQ(m["axes"][0]["points"].size(), 7u);
  EXPECT_NEAR(m["range"]["freq_min_hz"].get<double>(), 3837.47 - 0.536, 1e-6);  // no widening for a table
  EXPECT_NE(r.out.find("pre-averaged points"), std::string::npos);
  EXPECT_NE(r.out.find("Hz/°C"), std::string::npos);
}

// Many rows but no time column: most likely a time series with its time
// column named otherwise, so the missing column is reported.
// --rate-unit in any spelling of core/rate_unit.hpp names the model's unit
// (written as its symbol, the option recorded by its suffix); other text is
// bad usage, refused with the units it takes.
TEST(CalibrateCommand, RateUnitOptionNamesTheModelsUnit) {
  const auto dir = scratch_dir();
  std::string csv = "chamber_temp_c,die_c,rate_comp\n";
  for (int t = -10; t <= 50; t += 10)
    csv += std::to_string(t) + "," + std::to_string(t + 1.5) + "," + std::to_string(0.02 * t + 1.5) + "\n";
  write_file(dir / "points.csv", csv);
  const std::string common = "calibrate --input '" + (dir / "points.csv").string() +
                             "' --points --sensor-col die_c --rate-col rate_comp --out '" +
                             (dir / "model.json").string() + "' --bias-order 1";
  for (const auto& [given, symbol, suffix] : {std::tuple{"deg/s", "°/s", "dps"}, std::tuple{"radps", "rad/s", "radps"},
                                              std::tuple{"mdps", "m°/s", "mdps"}, std::tuple{"°/h", "°/h", "dph"}}) {
    const RunResult r = run_resotherm(common + " --rate-unit '" + given + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto m = nlohmann::json::parse(read_file(dir / "model.json"));
    EXPECT_EQ(m["units"]["rate"], symbol) << given;
    EXPECT_NE(r.out.find(std::string(" ") + symbol + "\n"), std::string::npos) << r.out;  // c0's unit
    bool recorded = false;
    for (const auto& [k, v] : m["provenance"]["options"].items())
      if (k == "rate_unit") recorded = v == suffix;
    EXPECT_TRUE(recorded) << m["provenance"].dump();
  }
  // No option and a name without a unit: the column's unit, described.
  ASSERT_EQ(run_resotherm(common).status, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "model.json"))["units"]["rate"], "unit of column 'rate_comp'");
  const RunResult bad = run_resotherm(common + " --rate-unit furlongs");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "resotherm: --rate-unit: expected deg/h, deg/s, mdeg/s or rad/s (or dph, dps, mdps, radps), got "
                     "'furlongs'\n");
  EXPECT_EQ(bad.out, "");
}

TEST(CalibrateCommand, ALongTableWithoutTimeIsAMissingColumn) {
  const auto dir = scratch_dir();
  std::string csv = "t,chamber_temp_c,freq_hz,rate_dph\n";
  for (int i = 0; i < 1000; ++i) csv += std::to_string(i) + ",20,3838.5,630\n";
  write_file(dir / "in.csv", csv);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no column 'time_s'"), std::string::npos) << r.err;
}

TEST(CalibrateCommand, ModelAndSummaryCarryTheFitsWithUnits) {
  const auto dir = scratch_dir();
  const Staircase chamber = paper_staircase();
  const GyroLog log = simulate_gyro(GyroTruth{}, chamber, chamber.duration_s(), 1.0, 41);
  write_gyro_csv(dir / "chamber.csv", log);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "chamber.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(read_file(dir / "model.json"));
  EXPECT_EQ(m["plateaus"]["holds"].size(), 7u);
  EXPECT_EQ(m["units"]["rate"], "°/h");
  EXPECT_TRUE(m["thermometer"].contains("max_residual_hz"));
  EXPECT_TRUE(m["thermometer"].contains("nonlinearity"));
  EXPECT_EQ(m["bias"]["std_errors"].size(), m["bias"]["coefficients"].size());
  EXPECT_FALSE(m["bias"]["order_scores"].empty());
  EXPECT_FALSE(m["bias"]["order_forced"].get<bool>());
  EXPECT_LT(m["range"]["temp_hat_min_c"].get<double>(), -9.9);
  EXPECT_GT(m["range"]["temp_hat_max_c"].get<double>(), 49.9);
  for (const char* s : {"Plateaus", "Thermometer", "Hz/°C", "Bias", "°/h", "Calibrated range", "residual"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  // --bias-order N forces it.
  const RunResult forced = run_resotherm("calibrate --input '" + (dir / "chamber.csv").string() + "' --out '" +
                                         (dir / "model4.json").string() + "' --bias-order 4");
  ASSERT_EQ(forced.status, 0) << forced.err;
  const auto m4 = nlohmann::json::parse(read_file(dir / "model4.json"));
  EXPECT_EQ(m4["bias"]["coefficients"].size(), 5u);
  EXPECT_TRUE(m4["bias"]["order_forced"].get<bool>());
}

TEST(CalibrateCommand, HelpHasAnExample) {
  const RunResult r = run_resotherm("calibrate --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("Example:"), std::string::npos);
  const RunResult c = run_resotherm("compensate --help");
  EXPECT_EQ(c.status, 0);
  EXPECT_NE(c.out.find("Example:"), std::string::npos);
}

}  // namespace
}  // namespace resotherm::test

namespace resotherm::test {
namespace {

// --out - writes the model to stdout; the summary then goes to stderr.
TEST(CalibrateCommand, ModelToStdout) {
  // Three points: two would leave no residual degree of freedom (no standard errors: refused).
  const RunResult r = run_resotherm("calibrate --input - --out - --bias-order 1",
                                    "chamber_temp_c,freq_hz,rate_dph\n0,3837.47,100\n20,3838.542,60\n40,3839.614,20\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out);
  EXPECT_NEAR(m["thermometer"]["k_hz_per_c"].get<double>(), 0.0536, 1e-12);
  EXPECT_NE(r.err.find("Thermometer"), std::string::npos);
}

}  // namespace
}  // namespace resotherm::test
