// `resotherm adev`: noise type, edf, confidence interval and IEEE 952 noise
// parameters in the output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "analysis/support/stable32_rows.hpp"
#include "support/cli.hpp"

namespace resotherm::test {
namespace {

std::string rate_csv(const std::filesystem::path& dir, const std::vector<double>& y, const char* column) {
  std::string text = std::string("time_s,") + column + "\n";
  char buf[64];
  for (std::size_t i = 0; i < y.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu,%.17g\n", i, y[i]);
    text += buf;
  }
  const auto path = dir / "rates.csv";
  write_file(path, text);
  return path.string();
}

TEST(AdevUncertaintyCli, AlphaAndIntervalsMatchStable32OnPhaseDat) {
  const auto csv = rate_csv(scratch_dir(), phase_dat_rates(), "y");
  const auto r = run_resotherm("adev --input " + csv + " --col y --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto rows = read_stable32_rows("phasedat/phase_dat_oadev_octave.txt");
  ASSERT_EQ(j["alpha"].size(), rows.size());
  ASSERT_EQ(j["ci_low"].size(), rows.size());
  EXPECT_DOUBLE_EQ(j["confidence"].get<double>(), 0.6826894921370859);  // Stable32's 1σ
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(rows[i].m);
    EXPECT_EQ(j["alpha"][i].get<int>(), rows[i].alpha);
    // Tolerances of tests/analysis/confidence_test.cpp: print precision plus
    // Stable32's iterated χ² for edf ≤ 100, its A&S approximation above
    // (we use the exact quantile: up to 5e-4 apart).
    const double sigma = j["adev"][i].get<double>();
    const bool large = j["edf"][i].get<double>() > 100;
    const double tol_lo = large ? 5e-4 : 1.5e-4 + 1e-4 * std::abs(rows[i].min_sigma / sigma - 1);
    const double tol_hi = large ? 5e-4 : 1.5e-4 + 1e-4 * std::abs(rows[i].max_sigma / sigma - 1);
    EXPECT_NEAR(j["ci_low"][i].get<double>() / rows[i].min_sigma, 1, tol_lo);
    EXPECT_NEAR(j["ci_high"][i].get<double>() / rows[i].max_sigma, 1, tol_hi);
    EXPECT_GT(j["edf"][i].get<double>(), 0);
  }
  // PHASE.DAT is white FM: the ARW region covers the whole curve.
  const auto& arw = j["noise_parameters"]["angle_random_walk"];
  EXPECT_TRUE(arw["found"].get<bool>());
  EXPECT_NEAR(arw["value"].get<double>(), 0.29, 0.02);  // σ(1 s) = 0.292 on a −½ line
  EXPECT_FALSE(j["noise_parameters"]["rate_ramp"]["found"].get<bool>());
}

TEST(AdevUncertaintyCli, DegreesPerHourGetCustomaryUnitsAndTheTableShowsIntervals) {
  // White rate at 1 Hz with σ(1 s) = 3 °/h: N = 0.05 °/√h.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 3.0);
  std::vector<double> y(20000);
  for (double& v : y) v = g(rng);
  const auto csv = rate_csv(scratch_dir(), y, "rate_dph");
  const auto r = run_resotherm("adev --input " + csv + " --col rate_dph --json --confidence 0.95");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["confidence"].get<double>(), 0.95);
  const auto& arw = j["noise_parameters"]["angle_random_walk"];
  EXPECT_EQ(arw["unit_customary"], "deg/sqrt(h)");
  EXPECT_NEAR(arw["value_customary"].get<double>(), 0.05, 0.0025);
  EXPECT_DOUBLE_EQ(arw["tau_min_s"].get<double>(), 1.0);

  const auto t = run_resotherm("adev --input " + csv + " --col rate_dph");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("ci_high"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("deg/sqrt(h)"), std::string::npos) << t.out;

  const auto m = run_resotherm("adev --input " + csv + " --col rate_dph --stat mdev --json");
  ASSERT_EQ(m.status, 0) << m.err;
  const auto jm = nlohmann::json::parse(m.out);
  EXPECT_FALSE(jm.contains("noise_parameters")) << "IEEE 952 reads Allan curves only";
  EXPECT_EQ(jm["ci_low"].size(), jm["mdev"].size());

  EXPECT_EQ(run_resotherm("adev --input " + csv + " --col rate_dph --confidence 1.5").status, 2);

  // Every m (5000 τ): α from the octaves, IEEE 952 read on an octave subset.
  const auto all = run_resotherm("adev --input " + csv + " --col rate_dph --taus all --json");
  ASSERT_EQ(all.status, 0) << all.err;
  const auto ja = nlohmann::json::parse(all.out);
  ASSERT_EQ(ja["alpha"].size(), ja["tau_s"].size());
  for (std::size_t i = 0; i < 100; ++i) EXPECT_EQ(ja["alpha"][i].get<int>(), 0) << i;
  EXPECT_NEAR(ja["noise_parameters"]["angle_random_walk"]["value_customary"].get<double>(), 0.05, 0.0025);
}

// End to end with the simulator: a 6 h static run at a constant 20 °C (no
// thermal drift) must give back the scenario's ARW (0.04 °/√h) within 10 %
// and bias instability (0.4 °/h) within 15 %: over seeds 1-4 N was within
// 0.5 %, B 0.402, 0.368, 0.352, 0.392 °/h (the simulator's flicker is a sum
// of 5 Gauss-Markov terms, and 6 h hold few long-τ averages). Its rate
// random walk (0.1 °/h/√h) stays under the floor within 6 h (σ(3300 s) =
// 0.055 °/h < 0.27 °/h), so K is not seen.
TEST(AdevUncertaintyCli, RecoversTheSimulatorsNoiseLevels) {
  const auto dir = scratch_dir();
  write_file(dir / "flat.csv", "time_s,temp_c\n0,20\n21600,20\n");
  const auto sim = run_resotherm("simulate --scenario paper-static --profile " + (dir / "flat.csv").string() +
                                 " --seed 1 --out " + (dir / "static.csv").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto r = run_resotherm("adev --input " + (dir / "static.csv").string() + " --col rate_dph --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto np = nlohmann::json::parse(r.out)["noise_parameters"];
  ASSERT_TRUE(np["angle_random_walk"]["found"].get<bool>());
  ASSERT_TRUE(np["bias_instability"]["found"].get<bool>());
  EXPECT_NEAR(np["angle_random_walk"]["value_customary"].get<double>() / 0.04, 1, 0.10);
  EXPECT_NEAR(np["bias_instability"]["value_customary"].get<double>() / 0.4, 1, 0.15);
  EXPECT_FALSE(np["rate_random_walk"]["found"].get<bool>());
}

}  // namespace
}  // namespace resotherm::test
