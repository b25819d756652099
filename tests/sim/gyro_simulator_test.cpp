// The simulator's samples: truth columns consistent with the physics, the
// readouts within their noise of the truth, the paper's chamber soaked.
#include "resotherm/sim/gyro_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "resotherm/sim/scenario.hpp"

namespace {

using namespace resotherm::sim;

TEST(GyroSimulator, EveryNamedScenarioExistsAndListsItsParameters) {
  for (const auto& name : scenario_names()) {
    const auto s = find_scenario(name);
    ASSERT_TRUE(s.has_value()) << name;
    EXPECT_EQ(s->name, name);
    EXPECT_EQ(s->chamber.problem(), nullptr) << name;
    EXPECT_GT(describe(*s).size(), 20u);
  }
  EXPECT_FALSE(find_scenario("no-such").has_value());
}

TEST(GyroSimulator, PaperScenariosHaveThePapersSchedule) {
  const auto chamber = *find_scenario("paper-chamber");
  ASSERT_EQ(chamber.plateaus.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(chamber.plateaus[i].setpoint_c, -10.0 + 10.0 * i);
    EXPECT_DOUBLE_EQ(chamber.plateaus[i].end_s - chamber.plateaus[i].start_s, 5400.0);  // 1.5 h
  }
  EXPECT_DOUBLE_EQ(find_scenario("paper-static")->duration_s, 6 * 3600.0);
}

TEST(GyroSimulator, TruthColumnsFollowThePhysicsAndReadoutsTheirNoise) {
  auto s = *find_scenario("paper-chamber");
  s.duration_s = 4 * 3600.0;
  GyroSimulator sim(s, 9);
  EXPECT_EQ(sim.sample_count(), 4 * 3600u + 1);
  const auto& n = s.gyro.noise;
  SimSample x;
  std::size_t i = 0;
  while (sim.next(x)) {
    ASSERT_DOUBLE_EQ(x.time_s, static_cast<double>(i++));
    ASSERT_DOUBLE_EQ(x.true_freq_hz, sim.truth().resonator.frequency_hz(x.resonator_temp_c));
    ASSERT_DOUBLE_EQ(x.true_bias_dph, sim.truth().bias.bias_dph(x.resonator_temp_c));
    // 6σ of the readout noise plus half a resolution step.
    ASSERT_NEAR(x.freq_hz, x.true_freq_hz, 6 * n.pll_sigma_hz + 0.5 / n.freq_counts_per_hz);
    ASSERT_NEAR(x.case_temp_c, x.true_case_temp_c, 6 * n.case_sensor_sigma_c + 0.5 / n.case_sensor_counts_per_c);
    ASSERT_DOUBLE_EQ(x.freq_hz, std::nearbyint(x.freq_hz * n.freq_counts_per_hz) / n.freq_counts_per_hz);
  }
}

TEST(GyroSimulator, PaperPlateausSettleAsTheTwoLagsPredict) {
  // At the end of a 1.5 h soak the resonator is still off its final value
  // (setpoint + self-heating) by a fraction of the last step that the two
  // lags fix: at most the step response's remainder
  //   R(t) = (τr·e^(−t/τr) − τc·e^(−t/τc))/(τr − τc)
  // at t = soak (as if the ramp were a step at its end), at least R at
  // t = soak + ramp (a step at its start).
  const auto s = *find_scenario("paper-chamber");
  const double tr = s.gyro.thermal.resonator_tau_s, tc = s.gyro.thermal.case_tau_s;
  auto remainder = [&](double t) { return (tr * std::exp(-t / tr) - tc * std::exp(-t / tc)) / (tr - tc); };
  GyroSimulator sim(s, 1);
  SimSample x;
  std::size_t p = 0;
  double previous_c = s.chamber.temperature_c(0.0);
  while (sim.next(x) && p < s.plateaus.size()) {
    const Soak& pl = s.plateaus[p];
    if (x.time_s + 0.5 >= pl.end_s) {
      const double step = pl.setpoint_c - previous_c;
      if (step == 0.0) {  // the log starts soaked at the first setpoint
        EXPECT_NEAR(x.resonator_temp_c, pl.setpoint_c + s.gyro.thermal.self_heating_c, 1e-9);
        ++p;
        continue;
      }
      const double ramp_s = std::abs(step) * 60.0;  // 1 °C/min
      const double soak_s = pl.end_s - pl.start_s;
      const double off = (pl.setpoint_c + s.gyro.thermal.self_heating_c - x.resonator_temp_c) / step;
      EXPECT_LE(off, remainder(soak_s)) << "plateau " << p;
      EXPECT_GE(off, remainder(soak_s + ramp_s)) << "plateau " << p;
      EXPECT_NEAR(x.true_case_temp_c, pl.setpoint_c, 0.01) << p;  // the case has settled
      previous_c = pl.setpoint_c;
      ++p;
    }
  }
  EXPECT_EQ(p, s.plateaus.size());
}

TEST(GyroSimulator, SameSeedSameSamplesOtherSeedOtherNoise) {
  auto s = *find_scenario("paper-static");
  s.duration_s = 600.0;
  GyroSimulator a(s, 5), b(s, 5), c(s, 6);
  SimSample xa, xb, xc;
  int differ = 0;
  while (a.next(xa) && b.next(xb) && c.next(xc)) {
    ASSERT_EQ(xa.rate_dph, xb.rate_dph);
    ASSERT_EQ(xa.freq_hz, xb.freq_hz);
    ASSERT_EQ(xa.case_temp_c, xb.case_temp_c);
    differ += xa.rate_dph != xc.rate_dph;
  }
  EXPECT_GT(differ, 5000);
}

}  // namespace
