// Gyros the Must-show cases did not tune for: other k signs and sizes,
// lags, gradient signs, bias shapes, sample rates and ramp schedules (with
// short holds between ramps). Each is calibrated on its ramp log and
// validated on a changing ambient against truth.
#include <gtest/gtest.h>

#include <cstdio>

#include "resotherm/calib/series_calibration.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/sim_table.hpp"
#include "support/gyro_generator.hpp"

namespace {

using namespace resotherm;

struct Variant {
  const char* name;
  double k, f0;
  std::array<double, 3> bias;
  double case_tau_s, res_tau_s, gradient, rate_hz;
  bool holds;
};

class SeriesRobustness : public ::testing::TestWithParam<Variant> {};

TEST_P(SeriesRobustness, WithinFloorAndKWithinTwoPercent) {
  const Variant& v = GetParam();
  sim::Scenario s = *sim::find_scenario("ramp-chamber");
  s.gyro.k_hz_per_c = v.k;
  s.gyro.f0_hz = v.f0;
  s.gyro.bias_coefficients_dph = v.bias;
  s.gyro.thermal.case_tau_s = v.case_tau_s;
  s.gyro.thermal.resonator_tau_s = v.res_tau_s;
  s.gyro.gradient_dph_per_c_per_min = v.gradient;
  s.rate_hz = v.rate_hz;
  if (v.holds)  // ramps with 40 min holds at three temperatures (too few soaks for plateaus)
    s = sim::with_profile(s, sim::ChamberProfile({{0, 0}, {3600, 30}, {6000, 30}, {9600, -10}, {12000, -10},
                                                  {18000, 50}, {20400, 50}, {24000, 10}}), "holds");
  sim::Scenario val = *sim::find_scenario("ramp-validation");
  val.gyro = s.gyro;
  const sim::SimTable log = sim::simulate_table(s, 100), run = sim::simulate_table(val, 101);
  calib::SeriesInput in{log.column("time_s"), log.column("chamber_temp_c"), {}, log.column("freq_hz"),
                        log.column("rate_dph"), {}};
  const calib::AxisCalibration c = calib::calibrate_series(in);
  ASSERT_TRUE(c.ok()) << c.message;
  std::vector<double> out(run.rows()), floor(run.rows());
  calib::compensate_series(calib::compensation_model(c), run.column("time_s"), run.column("freq_hz"), {},
                           run.column("rate_dph"), out);
  const auto rate = run.column("rate_dph"), tb = run.column("true_bias_dph");
  for (std::size_t i = 0; i < floor.size(); ++i) floor[i] = rate[i] - tb[i];
  const double sc = test::stability(out, val.rate_hz), sf = test::stability(floor, val.rate_hz);
  std::printf("  %s: method %s, k %+.3f %%, lag %.0f + %.0f s (truth %.0f + %.0f), order %d, d %.3g (truth %.3g), "
              "ratio %.3f\n",
              v.name, c.method == calib::Method::ramp ? "ramp" : "plateaus", 100 * (c.thermometer.k_hz_per_c / v.k - 1),
              c.lag_tau1_s, c.lag_tau2_s, v.case_tau_s, v.res_tau_s, c.bias.order, c.rate_coefficient, v.gradient,
              sc / sf);
  EXPECT_NEAR(c.thermometer.k_hz_per_c / v.k, 1.0, 0.02);
  EXPECT_LE(sc, 1.25 * sf);
}

INSTANTIATE_TEST_SUITE_P(
    UnseenGyros, SeriesRobustness,
    ::testing::Values(Variant{"NegativeK", -0.21, 14250.0, {-300.0, 12.0, 0.15}, 480, 1500, 20, 1, false},
                      Variant{"LongLagsNegativeGradient", 0.0536, 3837.4714, {1469.5, -36.92, -0.25}, 900, 2400, -35, 1, false},
                      Variant{"SingleLagNoGradient", 0.39, 25000.0, {800.0, -20.0, 0.3}, 1, 1200, 0, 1, false},
                      Variant{"TenHzWithHolds", 0.0536, 3837.4714, {1469.5, -36.92, -0.25}, 480, 1500, 20, 10, true},
                      Variant{"SmallBiasSmallGradient", 0.0536, 3837.4714, {5.0, 0.3, -0.004}, 300, 900, 2, 2, false}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
