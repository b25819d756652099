// resotherm calibrate on logs as real loggers write them: the BMI270
// two-temperature log (its author's straight line), burst logs, and
// pre-averaged points tables for every kind of model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

std::string fmt_row(double t, double temp, double rate) {
  char line[96];
  std::snprintf(line, sizeof line, "%.3f,%.5f,%.7f\n", t, temp, rate);
  return line;
}

// The published first-order fit over both sessions (shared/data/real/README.md).
TEST(CalibrateRealLog, Bmi270TwoTemperaturesGivesItsAuthorsLine) {
  const std::string log = shared_data("real/bmi270/bmi270_cold_hot.csv");
  if (!std::filesystem::exists(log)) GTEST_SKIP() << "no " << log;
  const auto dir = scratch_dir();
  const RunResult r = run_resotherm("calibrate --input " + q(log) + " --out " + q(dir / "bmi270.json") +
                                    " --sensor-col temp_c --rate-col gx_dps,gy_dps,gz_dps");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("cannot show curvature"), std::string::npos) << r.err;
  const auto m = nlohmann::json::parse(read_file(dir / "bmi270.json"));
  const double published[] = {0.019127, 0.012860, -0.001489};
  ASSERT_EQ(m["axes"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& b = m["axes"][i]["bias"];
    ASSERT_EQ(b["coefficients"].size(), 2u) << i;  // a straight line
    const double slope = b["coefficients"][1].get<double>();
    std::printf("  axis %zu: slope %.6f (published %.6f, %+.2f %%), ± %.2g\n", i, slope, published[i],
                100 * (slope / published[i] - 1), b["std_errors"][1].get<double>());
    EXPECT_NEAR(slope / published[i], 1.0, 0.005) << i;
    EXPECT_TRUE(std::isfinite(b["std_errors"][1].get<double>()));
    EXPECT_FALSE(b.contains("rate_term")) << i;
  }
  // The whole log was used (a 206 s log; the rate estimator's start-up is not
  // dropped without a rate term): the range spans both sessions.
  EXPECT_LT(m["axes"][0]["range"]["temp_hat_min_c"].get<double>(), 13.0);
  EXPECT_GT(m["axes"][0]["range"]["temp_hat_max_c"].get<double>(), 49.3);
}

// Bursts of 20 s every 10 min on a slow ramp: the first bursts (the warmest
// here) are kept and the log calibrates by the ramp method.
TEST(CalibrateRealLog, BurstLogKeepsItsFirstBursts) {
  const auto dir = scratch_dir();
  std::string csv = "time_s,temp_c,rate_dps\n";
  const double burst_s = 20, period_s = 600, hz = 50;
  for (int k = 0; k < 36; ++k)
    for (int j = 0; j < burst_s * hz; ++j) {
      const double t = k * period_s + j / hz;
      const double temp = 60.0 - 50.0 * t / (36 * period_s);  // cooling 60 → 10 °C
      const double noise = 0.01 * std::sin(12.9898 * (k * 1000 + j)) * 1.7;
      const double rate = 0.1 + 0.004 * temp - 3e-5 * temp * temp + noise;
      csv += fmt_row(t, temp, rate);
    }
  write_file(dir / "bursts.csv", csv);
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "bursts.csv") + " --out " + q(dir / "bursts.json") +
                                    " --sensor-col temp_c --rate-col rate_dps");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(read_file(dir / "bursts.json"));
  EXPECT_EQ(m["method"], "ramp");
  EXPECT_GT(m["axes"][0]["range"]["temp_hat_max_c"].get<double>(), 59.9);  // the first burst
  EXPECT_LT(m["axes"][0]["range"]["temp_hat_min_c"].get<double>(), 11.5);
  const auto& c = m["axes"][0]["bias"]["coefficients"];
  ASSERT_GE(c.size(), 3u);
  EXPECT_NEAR(c[1].get<double>(), 0.004, 2e-4);
  EXPECT_NEAR(c[2].get<double>(), -3e-5, 3e-6);
}

TEST(CalibrateRealLog, TwoPointTableIsRefusedNotWritten) {
  const auto dir = scratch_dir();
  write_file(dir / "two.csv", "chamber_temp_c,freq_hz,rate_dph\n-10,3836.934,1814.7\n50,3840.15,-971.0\n");
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "two.csv") + " --out " + q(dir / "two.json"));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.err.find("standard errors cannot be computed"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "two.json"));
  // Three points for a line: computable, written.
  write_file(dir / "three.csv",
             "chamber_temp_c,freq_hz,rate_dph\n-10,3836.934,1814.7\n20,3838.544,471.1\n50,3840.15,-971.0\n");
  const RunResult r3 = run_resotherm("calibrate --input " + q(dir / "three.csv") + " --out " + q(dir / "three.json") +
                                     " --bias-order 1");
  EXPECT_EQ(r3.status, 0) << r3.err;
  // Three points and a quadratic: no residual degree of freedom, refused.
  const RunResult r3q = run_resotherm("calibrate --input " + q(dir / "three.csv") + " --out " + q(dir / "three2.json") +
                                      " --bias-order 2");
  EXPECT_EQ(r3q.status, 1) << r3q.out;
  EXPECT_NE(r3q.err.find("cannot support"), std::string::npos) << r3q.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "three2.json"));
}

TEST(CalibrateRealLog, PointsTablesForDieSensorAndSeveralAxes) {
  const auto dir = scratch_dir();
  std::string csv = "die_temp_c,gx_dps,gy_dps\n";
  for (int t = -20; t <= 60; t += 10)
    csv += std::to_string(t) + "," + std::to_string(0.2 + 0.01 * t) + "," + std::to_string(-0.1 - 0.002 * t + 1e-4 * t * t) +
           "\n";
  write_file(dir / "die.csv", csv);
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "die.csv") + " --out " + q(dir / "die.json") +
                                    " --points --sensor-col die_temp_c --rate-col gx_dps,gy_dps");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(read_file(dir / "die.json"));
  EXPECT_EQ(m["method"], "points");
  ASSERT_EQ(m["axes"].size(), 2u);
  EXPECT_EQ(m["axes"][0]["thermometer"]["kind"], "sensor");
  const auto& x = m["axes"][0]["bias"]["coefficients"];
  const auto& y = m["axes"][1]["bias"]["coefficients"];
  ASSERT_GE(x.size(), 2u);
  ASSERT_GE(y.size(), 3u);
  EXPECT_NEAR(x[1].get<double>(), 0.01, 1e-6);
  EXPECT_NEAR(y[2].get<double>(), 1e-4, 1e-6);
  EXPECT_EQ(m["axes"][1]["points"].size(), 9u);
  EXPECT_NEAR(m["axes"][1]["points"][0]["rate"].get<double>(), -0.1 + 0.04 + 0.04, 1e-6);
  // Frequency thermometer, two axes, one shared frequency column.
  std::string f = "chamber_temp_c,freq_hz,rate_x_dph,rate_y_dph\n";
  for (int t = -10; t <= 50; t += 10)
    f += std::to_string(t) + "," + std::to_string(0.0536 * t + 3837.47) + "," + std::to_string(1469.5 - 36.92 * t) + "," +
         std::to_string(20.0 + 0.5 * t) + "\n";
  write_file(dir / "axes.csv", f);
  const RunResult r2 = run_resotherm("calibrate --input " + q(dir / "axes.csv") + " --out " + q(dir / "axes.json") +
                                     " --points --rate-col rate_x_dph,rate_y_dph --bias-order 1");
  ASSERT_EQ(r2.status, 0) << r2.err;
  const auto m2 = nlohmann::json::parse(read_file(dir / "axes.json"));
  ASSERT_EQ(m2["axes"].size(), 2u);
  EXPECT_NEAR(m2["axes"][1]["bias"]["coefficients"][1].get<double>(), 0.5, 1e-4);
  EXPECT_NEAR(m2["axes"][0]["thermometer"]["k_hz_per_c"].get<double>(), 0.0536, 1e-6);
}

}  // namespace
}  // namespace resotherm::test
