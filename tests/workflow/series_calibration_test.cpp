// (In tests/workflow: scored against the simulator, which calib must not depend on.)
// Whole-log calibration at library level, scored against simulator truth:
// calibrate a log (calib::calibrate_series), compensate a validation run
// under a changing temperature with the core compensator, and compare the
// 10 s bias stability with what the true model leaves (rate − true bias: the
// noise floor). Within 1.25× of the floor; the scale factor within 1.5× of
// its floor in ppm; k within 2 % from a lagged ramp-only log.
#include "resotherm/calib/series_calibration.hpp"
#include "resotherm/calib/log_units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "resotherm/sim/gyro_simulator.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/sim_table.hpp"
#include "support/gyro_generator.hpp"

namespace {

using namespace resotherm;
using core::ThermometerKind;

sim::Scenario scenario(const char* name) { return *sim::find_scenario(name); }

calib::SeriesInput input(const sim::SimTable& t, const std::string& rate, const std::string& freq = "freq_hz",
                         bool chamber = true) {
  calib::SeriesInput in;
  in.time_s = t.column("time_s");
  if (chamber) in.chamber_temp_c = t.column("chamber_temp_c");
  if (!freq.empty()) in.freq_hz = t.column(freq);
  in.rate = t.column(rate);
  return in;
}

struct Quality {
  double compensated = 0, floor = 0, raw = 0;
  double ratio() const { return compensated / floor; }
};

// Stability(10 s) of the compensated validation run against the floor.
Quality score(const calib::AxisCalibration& cal, const sim::SimTable& run, const std::string& rate,
              const std::string& true_bias, const std::string& freq, const std::string& sensor = "") {
  const auto t = run.column("time_s");
  const auto s = run.column(rate), b = run.column(true_bias);
  std::vector<double> out(s.size()), floor(s.size());
  calib::compensate_series(calib::compensation_model(cal), t, freq.empty() ? std::span<const double>{} : run.column(freq),
                           sensor.empty() ? std::span<const double>{} : run.column(sensor), s, out);
  for (std::size_t i = 0; i < s.size(); ++i) floor[i] = s[i] - b[i];
  const double hz = 1.0 / (t[1] - t[0]);
  Quality q;
  q.compensated = test::stability(out, hz);
  q.floor = test::stability(floor, hz);
  q.raw = test::stability(std::vector<double>(s.begin(), s.end()), hz);
  return q;
}

void print(const char* what, const calib::AxisCalibration& c, const Quality& q) {
  std::printf("  %s: order %d, rate term %s (d = %.4g ± %.2g), stability(10 s) raw %.4g, compensated %.4g, floor %.4g "
              "-> ratio %.3f\n",
              what, c.bias.order, c.rate_term ? "yes" : "no", c.rate_coefficient, c.rate_std_error, q.raw,
              q.compensated, q.floor, q.ratio());
}

TEST(SeriesCalibration, RampOnlyLogWithRateTermWithinFloorOnValidation) {
  const sim::SimTable cal_log = sim::simulate_table(scenario("ramp-chamber"), 1);
  const sim::SimTable run = sim::simulate_table(scenario("ramp-validation"), 2);
  const calib::AxisCalibration c = calib::calibrate_series(input(cal_log, "rate_dph"));
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_EQ(c.method, calib::Method::ramp) << c.method_reason;
  EXPECT_TRUE(c.rate_term) << c.rate_term_criterion;
  EXPECT_NEAR(c.rate_coefficient, 20.0, 2.0);  // °/h per °C/min, the simulator's gradient term
  EXPECT_NEAR(c.thermometer.k_hz_per_c / 0.0536, 1.0, 0.02);
  const Quality q = score(c, run, "rate_dph", "true_bias_dph", "freq_hz");
  print("ramp + dT/dt", c, q);
  std::printf("  k %.6g (%+.3f %%), f0 %.6f, lag %.0f s + %.0f s (truth 480 + 1500), heating mean %.3g sd %.3g, cooling "
              "mean %.3g sd %.3g\n",
              c.thermometer.k_hz_per_c, 100 * (c.thermometer.k_hz_per_c / 0.0536 - 1), c.thermometer.f0_hz, c.lag_tau1_s,
              c.lag_tau2_s, c.heating.mean, c.heating.sd, c.cooling.mean, c.cooling.sd);
  EXPECT_GT(q.raw, 10 * q.floor);
  EXPECT_LE(q.ratio(), 1.25);
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();

  // The same log without the term: what the term buys.
  calib::SeriesOptions off;
  off.rate_term = calib::TermChoice::off;
  const calib::AxisCalibration c0 = calib::calibrate_series(input(cal_log, "rate_dph"), off);
  ASSERT_TRUE(c0.ok()) << c0.message;
  const Quality q0 = score(c0, run, "rate_dph", "true_bias_dph", "freq_hz");
  print("ramp, no dT/dt term", c0, q0);
  EXPECT_GT(q0.ratio(), 1.5 * q.ratio());
  // Without it, heating and cooling cells sit on opposite sides of the fit (hysteresis).
  EXPECT_GT(c0.heating.mean - c0.cooling.mean, 5.0);
  EXPECT_LT(std::abs(c.heating.mean - c.cooling.mean), 1.0);
}

TEST(SeriesCalibration, KWithinTwoPercentFromLaggedRampOnlyLog) {
  const sim::SimTable t = sim::simulate_table(scenario("ramp-chamber"), 3);
  const calib::ThermalLagFit f = calib::fit_thermal_lag(t.column("time_s"), t.column("chamber_temp_c"), t.column("freq_hz"));
  ASSERT_TRUE(f.ok) << f.message;
  std::printf("  k %.6g (%+.3f %%), f0 %.6f Hz (true 3837.4714), tau %.1f s + %.1f s (truth 480 + 1500), residual sd "
              "%.3g Hz (no lag: %.3g Hz), %d evaluations\n",
              f.k_hz_per_c, 100 * (f.k_hz_per_c / 0.0536 - 1), f.f0_hz, f.tau1_s, f.tau2_s, f.residual_sd_hz,
              f.no_lag_residual_sd_hz, f.evaluations);
  EXPECT_NEAR(f.k_hz_per_c / 0.0536, 1.0, 0.02);
  EXPECT_NEAR(f.f0_hz, 3837.4714, 0.02);
  EXPECT_NEAR(f.tau1_s + f.tau2_s, 1980.0, 0.1 * 1980.0);
  EXPECT_NEAR(f.tau1_s, 480.0, 0.35 * 480.0);
  EXPECT_NEAR(f.tau2_s, 1500.0, 0.2 * 1500.0);
  // A line against the chamber reading, ignoring the lag, is far off.
  EXPECT_GT(f.no_lag_residual_sd_hz, 20 * f.residual_sd_hz);
}

TEST(SeriesCalibration, NoTemperatureColumn) {
  const sim::SimTable cal_log = sim::simulate_table(scenario("ramp-chamber"), 4);
  const sim::SimTable run = sim::simulate_table(scenario("ramp-validation"), 5);
  calib::SeriesOptions o;
  o.thermometer = ThermometerKind::none;
  const calib::AxisCalibration c = calib::calibrate_series(input(cal_log, "rate_dph", "freq_hz", false), o);
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_EQ(c.thermometer.k_hz_per_c, 0.0);  // no k claimed
  EXPECT_GT(c.freq_ref_hz, 3837.0);
  const Quality q = score(c, run, "rate_dph", "true_bias_dph", "freq_hz");
  print("no reference", c, q);
  // d in °/h per Hz/min: 20 °/h per °C/min over k.
  EXPECT_NEAR(c.rate_coefficient, 20.0 / 0.0536, 0.1 * 20.0 / 0.0536);
  EXPECT_LE(q.ratio(), 1.25);
}

TEST(SeriesCalibration, MemsDieSensorInDegreesPerSecond) {
  const sim::Scenario s = scenario("mems-die-sensor");
  const sim::SimTable cal_log = sim::simulate_table(s, 6);
  // Validation: the IMU in a changing ambient 0 → 45 → 10 °C at 0.5 °C/min, then held.
  const sim::Scenario v = sim::with_profile(s, sim::ChamberProfile({{0, 0}, {5400, 45}, {9600, 10}, {12000, 10}}), "test");
  const sim::SimTable run = sim::simulate_table(v, 7);
  calib::SeriesOptions o;
  o.thermometer = ThermometerKind::sensor;
  calib::SeriesInput in = input(cal_log, "rate_dps", "", false);
  in.sensor_temp_c = cal_log.column("die_temp_c");
  const calib::AxisCalibration c = calib::calibrate_series(in, o);
  ASSERT_TRUE(c.ok()) << c.message;
  const Quality q = score(c, run, "rate_dps", "true_bias_dps", "", "die_temp_c");
  print("MEMS die sensor (deg/s)", c, q);
  EXPECT_NEAR(c.bias.coefficients[1], 0.007, 0.0007);  // °/s/°C (the die sensor reads the die, not the chamber)
  EXPECT_GT(q.raw, 10 * q.floor);
  EXPECT_LE(q.ratio(), 1.25);
}

TEST(SeriesCalibration, ScaleFactorFromRateTable) {
  const sim::Scenario s = scenario("rate-table");
  const sim::SimTable cal_log = sim::simulate_table(s, 8);
  const sim::Scenario v = sim::with_profile(s, sim::ChamberProfile({{0, 5}, {9000, 40}, {18000, 0}}), "test");
  const sim::SimTable run = sim::simulate_table(v, 9);
  calib::SeriesInput in = input(cal_log, "rate_dph");
  in.ref_rate = cal_log.column("ref_rate_dph");
  const calib::AxisCalibration c = calib::calibrate_series(in);
  ASSERT_TRUE(c.ok()) << c.message;
  ASSERT_EQ(c.scale_factor_ppm.size(), 3u);
  std::printf("  SF: %.3f ± %.2f ppm, %.4f ± %.3f ppm/°C, %.5f ± %.4f ppm/°C² (truth 40, 1.5, -0.02, vs T_res = T̂ + 0.6)\n",
              c.scale_factor_ppm[0], c.scale_factor_std_error_ppm[0], c.scale_factor_ppm[1],
              c.scale_factor_std_error_ppm[1], c.scale_factor_ppm[2], c.scale_factor_std_error_ppm[2]);
  // Per table segment at Ω ≠ 0: the scale-factor error (mean output − Ω)/Ω in ppm,
  // compensated by the model and by the truth.
  const auto t = run.column("time_s"), rate = run.column("rate_dph"), ref = run.column("ref_rate_dph");
  const auto tb = run.column("true_bias_dph"), tsf = run.column("true_scale_factor_ppm");
  std::vector<double> out(rate.size());
  calib::compensate_series(calib::compensation_model(c), t, run.column("freq_hz"), {}, rate, out);
  double e_model = 0, e_true = 0;
  int segments = 0;
  for (std::size_t i = 0; i < t.size();) {
    std::size_t j = i;
    while (j < t.size() && ref[j] == ref[i]) ++j;
    if (ref[i] != 0.0 && j - i > 60) {
      double sm = 0, st = 0;
      for (std::size_t k = i + 2; k < j; ++k) {
        sm += out[k];
        st += (rate[k] - tb[k]) / (1.0 + 1e-6 * tsf[k]);
      }
      const double m = static_cast<double>(j - i - 2);
      const double em = (sm / m - ref[i]) / ref[i] * 1e6, et = (st / m - ref[i]) / ref[i] * 1e6;
      e_model += em * em, e_true += et * et;
      ++segments;
    }
    i = j;
  }
  e_model = std::sqrt(e_model / segments), e_true = std::sqrt(e_true / segments);
  std::printf("  scale-factor error over %d segments: model %.3f ppm rms, floor (true model) %.3f ppm -> ratio %.3f\n",
              segments, e_model, e_true, e_model / e_true);
  EXPECT_LE(e_model, 1.5 * e_true);
  // The bias as well, on the Ω = 0 run: the plain validation.
  EXPECT_LT(c.band.front().sf_sigma_ppm, 2.0);
}

TEST(SeriesCalibration, ThreeAxesOneFrequencyEachAndShared) {
  sim::Scenario s = scenario("three-axis");
  const sim::SimTable cal_log = sim::simulate_table(s, 10);
  sim::Scenario v = scenario("ramp-validation");
  v.gyro.gradient_dph_per_c_per_min = 0.0;
  v.extra_axes = s.extra_axes;
  const sim::SimTable run = sim::simulate_table(v, 11);
  std::vector<calib::SeriesInput> axes;
  for (const char* a : {"x", "y", "z"})
    axes.push_back(input(cal_log, std::string("rate_") + a + "_dph", std::string("freq_") + a + "_hz"));
  const auto cals = calib::calibrate_axes(axes);
  ASSERT_EQ(cals.size(), 3u);
  const double k_true[] = {0.0536, 0.0612, -0.0488};
  for (int i = 0; i < 3; ++i) {
    const std::string a = std::string(1, "xyz"[i]);
    ASSERT_TRUE(cals[i].ok()) << a << ": " << cals[i].message;
    EXPECT_NEAR(cals[i].thermometer.k_hz_per_c / k_true[i], 1.0, 0.02) << a;
    const Quality q = score(cals[i], run, "rate_" + a + "_dph", "true_bias_" + a + "_dph", "freq_" + a + "_hz");
    print(("axis " + a).c_str(), cals[i], q);
    EXPECT_LE(q.ratio(), 1.25) << a;
  }
  // One shared thermometer (axis x's frequency) for all three axes.
  s.shared_frequency = true;
  v.shared_frequency = true;
  const sim::SimTable cal2 = sim::simulate_table(s, 12), run2 = sim::simulate_table(v, 13);
  for (const char* a : {"y", "z"}) {
    const auto c = calib::calibrate_series(input(cal2, std::string("rate_") + a + "_dph", "freq_hz"));
    ASSERT_TRUE(c.ok()) << c.message;
    const Quality q = score(c, run2, std::string("rate_") + a + "_dph", std::string("true_bias_") + a + "_dph", "freq_hz");
    print((std::string("shared thermometer, axis ") + a).c_str(), c, q);
    EXPECT_LE(q.ratio(), 1.25) << a;
  }
}

// --- Never a silent degenerate model.

TEST(SeriesCalibration, TwoTemperatureLogIsAStraightLineWithWarning) {
  sim::Scenario s = scenario("ramp-chamber");
  s.gyro.thermal = {60.0, 120.0, 0.6};
  s = sim::with_profile(s, sim::ChamberProfile({{0, 20}, {10800, 20}, {11400, 40}, {21600, 40}}), "two temperatures");
  const sim::SimTable t = sim::simulate_table(s, 14);
  const calib::AxisCalibration c = calib::calibrate_series(input(t, "rate_dph"));
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_EQ(c.bias.order, 1);
  EXPECT_FALSE(c.rate_term);
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings.front().find("cannot show curvature"), std::string::npos) << c.warnings.front();
  for (const auto& w : c.warnings) std::printf("  %s\n", w.c_str());
  // The line through the two holds: the true bias's chord between them
  // (c0 + c1·T + c2·T² of the simulator at T̂ = 20.6 and 40.6 °C: slope c1 + c2·(T1 + T2)).
  EXPECT_NEAR(c.bias.coefficients[1], -36.92 - 0.25 * (20.6 + 40.6), 1.0);
  std::vector<double> std_errors = c.bias.std_errors;
  for (double e : std_errors) EXPECT_TRUE(std::isfinite(e) && e > 0) << e;
  // More than a line from two temperatures is refused.
  calib::SeriesOptions two;
  two.bias_order = 2;
  const calib::AxisCalibration c2 = calib::calibrate_series(input(t, "rate_dph"), two);
  EXPECT_EQ(c2.status, calib::SeriesStatus::bias_failed);
  EXPECT_NE(c2.message.find("cannot support"), std::string::npos) << c2.message;
  calib::SeriesOptions p;
  p.method = calib::Method::plateaus;
  const calib::AxisCalibration cp = calib::calibrate_series(input(t, "rate_dph"), p);
  EXPECT_EQ(cp.status, calib::SeriesStatus::too_few_temperatures);
  EXPECT_NE(cp.message.find("found 2 usable (settled) plateaus"), std::string::npos) << cp.message;
}

TEST(SeriesCalibration, OrderSixOnSevenPointsIsAnError) {
  std::vector<calib::CalibrationPoint> pts;
  for (int i = 0; i < 7; ++i) {
    const double T = -10.0 + 10.0 * i;
    pts.push_back({T, 3837.47 + 0.0536 * T, 1469.5 - 36.92 * T - 0.25 * T * T, 0.001});
  }
  const calib::Calibration c = calib::calibrate(pts, {.bias_order = 6});
  EXPECT_EQ(c.status, calib::CalibrationStatus::bias_failed);
  EXPECT_NE(c.message.find("cannot support"), std::string::npos) << c.message;
  EXPECT_TRUE(calib::calibrate(pts, {.bias_order = 5}).ok());
  // And on a log: an order beyond the distinct temperatures it holds.
  sim::Scenario s = scenario("ramp-chamber");
  s.duration_s = 4000;
  const sim::SimTable t = sim::simulate_table(s, 15);
  calib::SeriesOptions o;
  o.bins = 7;
  o.bias_order = 6;
  const calib::AxisCalibration cs = calib::calibrate_series(input(t, "rate_dph"), o);
  EXPECT_EQ(cs.status, calib::SeriesStatus::bias_failed);
  EXPECT_NE(cs.message.find("cannot support"), std::string::npos) << cs.message;
}

TEST(SeriesCalibration, DriftFarAboveNoiseWarnsAndStrictFails) {
  const sim::SimTable t = sim::simulate_table(scenario("ramp-chamber"), 16);
  calib::SeriesOptions o;
  o.bias_order = 1;  // a line through a quadratic bias: drift of tens of °/h
  o.rate_term = calib::TermChoice::off;
  const calib::AxisCalibration c = calib::calibrate_series(input(t, "rate_dph"), o);
  ASSERT_TRUE(c.ok()) << c.message;
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings.front().find("drift far above the noise"), std::string::npos);
  // It names the structural choice that failed and the option that helps.
  EXPECT_NE(c.warnings.front().find("order: the bias order 1 is forced: try --bias-order auto"), std::string::npos)
      << c.warnings.front();
  o.strict = true;
  EXPECT_EQ(calib::calibrate_series(input(t, "rate_dph"), o).status, calib::SeriesStatus::drift);
  // The dT/dt term left out of a log that needs it: heating and cooling
  // cells apart, the rate term named.
  calib::SeriesOptions no_rate;
  no_rate.rate_term = calib::TermChoice::off;
  no_rate.bias_order = 2;
  const calib::AxisCalibration cr = calib::calibrate_series(input(t, "rate_dph"), no_rate);
  ASSERT_TRUE(cr.ok()) << cr.message;
  ASSERT_FALSE(cr.warnings.empty()) << "drift " << cr.drift;
  EXPECT_NE(cr.warnings.front().find("rate term: heating and cooling cells differ"), std::string::npos)
      << cr.warnings.front();
  EXPECT_NE(cr.warnings.front().find("--rate-term on"), std::string::npos);
}

TEST(SeriesCalibration, StaircaseStillGoesToPlateausAndCovarianceBandIsConsistent) {
  sim::Scenario s = scenario("paper-chamber");
  const sim::SimTable t = sim::simulate_table([&] {
    s.gyro.die_sensor.enabled = true;  // any extension: the table writer (same physics)
    return s;
  }(), 17);
  const calib::AxisCalibration c = calib::calibrate_series(input(t, "rate_dph"));
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_EQ(c.method, calib::Method::plateaus) << c.method_reason;
  // The ramp method on the same log: the band's 1σ at the centre is the
  // propagated covariance, and the model agrees with the plateau model there.
  calib::SeriesOptions r;
  r.method = calib::Method::ramp;
  const calib::AxisCalibration cr = calib::calibrate_series(input(t, "rate_dph"), r);
  ASSERT_TRUE(cr.ok()) << cr.message;
  const auto& mid = cr.band[cr.band.size() / 2];
  double var = 0;
  for (std::size_t i = 0; i < cr.bias_covariance.size(); ++i)
    for (std::size_t j = 0; j < cr.bias_covariance.size(); ++j)
      var += std::pow(mid.x, static_cast<double>(i + j)) * cr.bias_covariance[i][j];
  EXPECT_NEAR(mid.q_sigma, std::sqrt(var), 1e-9 * (1 + std::sqrt(var)));
  EXPECT_NEAR(calib::bias_sigma(cr, mid.x), mid.q_sigma, 1e-9 * (1 + mid.q_sigma));
  // Wider at the ends of the range than in the middle (a fitted polynomial).
  EXPECT_GT(cr.band.front().q_sigma, mid.q_sigma);
  EXPECT_GT(cr.band.back().q_sigma, mid.q_sigma);
  EXPECT_GT(mid.q_sigma, 0.0);
  // Both models at the same frequency (each through its own thermometer: the
  // bias is a function of f, whatever (k, f0) each method found).
  const double f = cr.thermometer.f0_hz + cr.thermometer.k_hz_per_c * mid.x;
  const double q_plateau = fit::evaluate_polynomial(c.bias.coefficients, (f - c.thermometer.f0_hz) / c.thermometer.k_hz_per_c);
  EXPECT_NEAR(mid.q, q_plateau, 2.0);  // °/h, two methods, one gyro
}

TEST(LogUnits, ConvertToTheBaseUnits) {
  std::vector<double> t{1500.0, 2500.0}, k{273.15, 300.0};
  calib::convert(t, *calib::time_unit("ms"));
  calib::convert(k, *calib::temp_unit("K"));
  EXPECT_DOUBLE_EQ(t[0], 1.5);
  EXPECT_DOUBLE_EQ(k[0], 0.0);
  EXPECT_NEAR(k[1], 26.85, 1e-12);
  EXPECT_DOUBLE_EQ(calib::freq_unit("kHz")->scale, 1e3);
  // The rate units are core/rate_unit.hpp's (tests/core/rate_unit_test.cpp).
  EXPECT_FALSE(calib::time_unit("min").has_value());
}

}  // namespace
