// The extended scenarios' simulator terms against their definitions: the gradient term
// is g·dT/dt of the resonator (checked against a numerical derivative of the
// truth column), the scale factor multiplies the table rate, the die sensor
// follows the die within its noise, axes are independent gyros.
#include <gtest/gtest.h>

#include <cmath>

#include "resotherm/error.hpp"
#include "resotherm/sim/gyro_simulator.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/sim_table.hpp"

namespace {

using namespace resotherm::sim;

TEST(ExtendedScenarios, GradientTermIsTheResonatorsTemperatureRate) {
  Scenario s = *find_scenario("ramp-chamber");
  s.duration_s = 9000.0;
  const SimTable t = simulate_table(s, 1);
  const auto T = t.column("resonator_temp_c");
  const auto r = t.column("true_temp_rate_c_per_min");
  const auto bias = t.column("true_bias_dph");
  const GyroTruth truth = derive_truth(s.gyro);
  double max_rate = 0.0;
  for (std::size_t i = 1; i + 1 < T.size(); ++i) {
    const double numeric = 60.0 * (T[i + 1] - T[i - 1]) / 2.0;  // central difference, °C/min (Δt = 1 s)
    ASSERT_NEAR(r[i], numeric, 2e-5) << i;
    ASSERT_NEAR(bias[i], truth.bias.bias_dph(T[i]) + 20.0 * r[i], 1e-9);
    max_rate = std::max(max_rate, std::abs(r[i]));
  }
  EXPECT_GT(max_rate, 0.3);  // the ramps reach the resonator
  EXPECT_LT(max_rate, 0.5);  // but not faster than the chamber's 0.5 °C/min
}

TEST(ExtendedScenarios, TwoStageLagOfTheRampIsTheSumOfTheTimeConstants) {
  // A ramp a·t from equilibrium through two lags τ1, τ2: the output lags by
  //   a·[τ1 + τ2 − (τ2²·e^(−t/τ2) − τ1²·e^(−t/τ1))/(τ2 − τ1)],
  // settling to a·(τ1 + τ2) (= 33 min of ramp).
  Scenario s = *find_scenario("ramp-chamber");
  s.duration_s = 7200.0;
  const SimTable t = simulate_table(s, 2);
  const double tc = t.column("chamber_temp_c")[7000], tr = t.column("resonator_temp_c")[7000];
  const double a = 0.5 / 60.0, t1 = 480.0, t2 = 1500.0, time = 7000.0;
  const double lag = a * (t1 + t2 - (t2 * t2 * std::exp(-time / t2) - t1 * t1 * std::exp(-time / t1)) / (t2 - t1));
  EXPECT_NEAR(tc - (tr - s.gyro.thermal.self_heating_c), lag, 1e-4);
}

TEST(ExtendedScenarios, RateTableScaleFactorAndReferenceColumn) {
  Scenario s = *find_scenario("rate-table");
  s.duration_s = 1200.0;
  s.gyro.noise = NoiseSettings{};
  const SimTable t = simulate_table(s, 3);
  const auto ref = t.column("ref_rate_dph"), rate = t.column("rate_dph"), bias = t.column("true_bias_dph");
  const auto sf = t.column("true_scale_factor_ppm"), T = t.column("resonator_temp_c");
  EXPECT_EQ(ref[0], 0.0);
  EXPECT_EQ(ref[130], 36000.0);
  EXPECT_EQ(ref[370], 180000.0);
  for (std::size_t i = 0; i < t.rows(); ++i) {
    ASSERT_NEAR(sf[i], 40.0 + 1.5 * T[i] - 0.02 * T[i] * T[i], 1e-6);
    // Output = SF·Ω + q + noise (a few °/h at 1 Hz).
    ASSERT_NEAR(rate[i], (1.0 + 1e-6 * sf[i]) * ref[i] + bias[i], 15.0);
  }
}

TEST(ExtendedScenarios, MemsDieSensorInDegreesPerSecond) {
  Scenario s = *find_scenario("mems-die-sensor");
  s.duration_s = 3000.0;
  const SimTable t = simulate_table(s, 4);
  EXPECT_THROW(t.column("freq_hz"), resotherm::RequestError);
  const auto die = t.column("die_temp_c"), tdie = t.column("true_die_temp_c"), T = t.column("resonator_temp_c");
  const auto rate = t.column("rate_dps"), bias = t.column("true_bias_dps");
  double sum = 0.0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    ASSERT_NEAR(die[i], tdie[i], 6 * 0.03 + 0.5 / 128.0);
    ASSERT_NEAR(tdie[i], T[i], 0.4);  // 20 s behind a die moving ≤ 1 °C/min
    ASSERT_DOUBLE_EQ(die[i] * 128.0, std::nearbyint(die[i] * 128.0));
    sum += rate[i] - bias[i];
  }
  EXPECT_NEAR(bias[0], 0.15 - 0.007 * 10.0, 0.03);  // °/s at about −10 °C
  EXPECT_NEAR(sum / t.rows(), 0.0, 0.005);           // noise about the truth, °/s
}

// Any unit of core/rate_unit.hpp's table: the same gyro, its columns named
// and scaled for that unit.
TEST(ExtendedScenarios, RateColumnsInTheScenariosUnit) {
  Scenario s = *find_scenario("mems-die-sensor");
  s.duration_s = 100.0;
  const SimTable dps = simulate_table(s, 4);
  s.rate_unit = resotherm::core::RateUnit::rad_per_s;
  const SimTable radps = simulate_table(s, 4);
  const auto a = dps.column("true_bias_dps"), b = radps.column("true_bias_radps");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(b[i], a[i] * M_PI / 180.0, 1e-15);
  s.rate_unit = resotherm::core::RateUnit::unknown;
  EXPECT_THROW(simulate_table(s, 4), resotherm::RequestError);
}

TEST(ExtendedScenarios, ThreeAxesEachTheirOwnGyro) {
  Scenario s = *find_scenario("three-axis");
  s.duration_s = 600.0;
  const SimTable t = simulate_table(s, 5);
  EXPECT_EQ(axis_names(s), (std::vector<std::string>{"x", "y", "z"}));
  const auto fx = t.column("freq_x_hz"), fz = t.column("freq_z_hz");
  EXPECT_NEAR(fx[0], 3837.4714 - 10 * 0.0536, 0.01);
  EXPECT_NEAR(fz[0], 3779.12 + 10 * 0.0488, 0.01);
  EXPECT_NE(t.column("rate_x_dph")[5] - t.column("true_bias_x_dph")[5],
            t.column("rate_y_dph")[5] - t.column("true_bias_y_dph")[5]);
  s.shared_frequency = true;
  const SimTable shared = simulate_table(s, 5);
  EXPECT_NO_THROW(shared.column("freq_hz"));
  EXPECT_THROW(shared.column("freq_y_hz"), resotherm::RequestError);
}

TEST(ExtendedScenarios, PaperAndAmbientScenariosAreNotExtended) {
  for (const char* n : {"paper-chamber", "paper-static", "ambient-swing", "power-on"})
    EXPECT_FALSE(find_scenario(n)->extended()) << n;
  for (const char* n : {"ramp-chamber", "ramp-validation", "mems-die-sensor", "rate-table", "three-axis"})
    EXPECT_TRUE(find_scenario(n)->extended()) << n;
}

}  // namespace
