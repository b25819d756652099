// Calibration scored on gyros from a second simulator family
// (support/independent_gyro.hpp, written apart from src/sim/): parallel
// thermal paths, a quartic bias, a gradient term on the resonator's own
// instantaneous dT/dt, a cubic scale factor, rate-table steps of 3 min,
// full-scale rate words and PLL slips. Each case: calibrate on the family's
// chamber log, compensate an independent validation run (a ±36 °C sine of
// 2 h period) and compare its 10 s bias stability with the floor (rate −
// true thermal bias) and with a plain least squares on the raw samples.
// docs/calibration-generalisation.md tabulates the printed lines.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "resotherm/calib/series_calibration.hpp"
#include "support/gyro_generator.hpp"
#include "support/independent_gyro.hpp"

namespace {

using namespace resotherm;
namespace ind = test::independent;

// −20 °C soak, up to 60 at 0.4 °C/min, hold, down to −20, hold, back to 20.
std::function<double(double)> chamber_ramps() {
  return ind::profile({{0, -20}, {7200, -20}, {19200, 60}, {22800, 60}, {34800, -20}, {38400, -20}, {44400, 20}});
}
std::function<double(double)> sine_run() {
  return [](double t) { return 20.0 + 36.0 * std::sin(2 * M_PI * t / 7200.0); };
}
double no_table(double) { return 0.0; }

calib::SeriesInput input(const ind::Log& l, core::ThermometerKind kind) {
  calib::SeriesInput in;
  in.time_s = l.time_s;
  if (kind == core::ThermometerKind::frequency) in.chamber_temp_c = l.chamber_c;
  if (kind == core::ThermometerKind::sensor) in.sensor_temp_c = l.sensor_c;
  else in.freq_hz = l.freq_hz;
  in.rate = l.rate;
  return in;
}

// The thermometer variable of a calibration on another log.
std::vector<double> thermometer_of(const calib::AxisCalibration& c, const ind::Log& l) {
  std::vector<double> x(l.time_s.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = c.kind == core::ThermometerKind::sensor ? l.sensor_c[i]
           : c.kind == core::ThermometerKind::none ? l.freq_hz[i] - c.freq_ref_hz
                                                   : (l.freq_hz[i] - c.thermometer.f0_hz) / c.thermometer.k_hz_per_c;
  return x;
}

// The plain least squares: every raw sample, no cleaning, no cells: the
// output against 1, x..x⁴ and a 20 s backward slope of x (°C/min), and with
// a table Ω·(1, x, x², x³); x the same thermometer as resotherm's.
struct PlainFit {
  Eigen::VectorXd b;
  double c = 0, h = 1;
  bool slope = true, table = false;
};
Eigen::RowVectorXd plain_row(const PlainFit& p, const std::vector<double>& x, const ind::Log& l, std::size_t i) {
  const std::size_t lag = static_cast<std::size_t>(20.0 / (l.time_s[1] - l.time_s[0]));
  const int cols = 5 + (p.slope ? 1 : 0) + (p.table ? 4 : 0);
  Eigen::RowVectorXd r(cols);
  const double u = (x[i] - p.c) / p.h;
  int k = 0;
  for (int j = 0; j <= 4; ++j) r(k++) = std::pow(u, j);
  if (p.slope) r(k++) = i >= lag ? (x[i] - x[i - lag]) / 20.0 * 60.0 : 0.0;
  if (p.table)
    for (int j = 0; j <= 3; ++j) r(k++) = 1e-6 * l.ref_rate[i] * std::pow(u, j);
  return r;
}
PlainFit plain_fit(const std::vector<double>& x, const ind::Log& l, bool slope, bool table) {
  PlainFit p;
  p.slope = slope, p.table = table;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  p.c = 0.5 * (*lo + *hi), p.h = 0.5 * (*hi - *lo);
  const std::size_t n = x.size();
  Eigen::MatrixXd a(n, 5 + (slope ? 1 : 0) + (table ? 4 : 0));
  Eigen::VectorXd y(n);
  for (std::size_t i = 0; i < n; ++i) a.row(i) = plain_row(p, x, l, i), y(i) = l.rate[i] - l.ref_rate[i];
  p.b = a.colPivHouseholderQr().solve(y);
  return p;
}
std::vector<double> plain_compensate(const PlainFit& p, const std::vector<double>& x, const ind::Log& l) {
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = l.rate[i] - (plain_row(p, x, l, i) * p.b)(0);
  return out;
}

struct Score {
  double floor = 0, resotherm = 0, plain = 0;
};

Score score_bias(const calib::AxisCalibration& c, const PlainFit& p, const calib::AxisCalibration& thermometer,
                 const ind::Log& run) {
  const std::size_t n = run.time_s.size();
  std::vector<double> out(n), floor(n);
  calib::compensate_series(calib::compensation_model(c), run.time_s,
                           c.kind == core::ThermometerKind::sensor ? std::span<const double>{} : run.freq_hz,
                           c.kind == core::ThermometerKind::sensor ? std::span<const double>(run.sensor_c) : std::span<const double>{},
                           run.rate, out);
  for (std::size_t i = 0; i < n; ++i) floor[i] = run.rate[i] - run.true_bias[i];
  const double hz = 1.0 / (run.time_s[1] - run.time_s[0]);
  Score s;
  s.floor = test::stability(floor, hz);
  s.resotherm = test::stability(out, hz);
  s.plain = test::stability(plain_compensate(p, thermometer_of(thermometer, run), run), hz);
  return s;
}

void print(const char* what, const calib::AxisCalibration& c, const Score& s) {
  std::printf("  | %s | %.4g | %.4g (%.3f×) | %.4g (%.3f×) | order %d, rate term %s (τ %g s, d = %.4g), outliers %zu "
              "rows, CV %.3g, in-sample %.3g |\n",
              what, s.floor, s.resotherm, s.resotherm / s.floor, s.plain, s.plain / s.floor, c.bias.order,
              c.rate_term ? "yes" : "no", c.filter_tau_s, c.rate_coefficient, c.outliers.rows, c.cv_residual,
              c.in_sample_residual);
}

ind::Gyro gradient_gyro() {
  ind::Gyro g;
  g.gradient_dph_per_c_per_min = 15.0;
  return g;
}

TEST(Generalisation, RampWithGradientTermAndK) {
  const ind::Gyro g = gradient_gyro();
  const ind::Log cal = ind::simulate(g, chamber_ramps(), no_table, 44400, 1.0, 101);
  const ind::Log run = ind::simulate(g, sine_run(), no_table, 28800, 1.0, 102);
  const auto c = calib::calibrate_series(input(cal, core::ThermometerKind::frequency));
  ASSERT_TRUE(c.ok()) << c.message;
  const Score s = score_bias(c, plain_fit(thermometer_of(c, cal), cal, true, false), c, run);
  print("ramp, gradient term 15 °/h per °C/min", c, s);
  std::printf("    k %.6g Hz/°C (truth -1.84, %+.3f %%), d %.4g ± %.2g (truth 15)\n", c.thermometer.k_hz_per_c,
              100 * (c.thermometer.k_hz_per_c / -1.84 - 1), c.rate_coefficient, c.rate_std_error);
  EXPECT_NEAR(c.thermometer.k_hz_per_c / -1.84, 1.0, 0.02);
  EXPECT_TRUE(c.rate_term);
  EXPECT_LE(s.resotherm / s.floor, 1.25);
  // What the choice of τ buys: the rate term at a fixed τ = 120 s.
  calib::SeriesOptions fixed;
  fixed.filter_tau_s = 120.0;
  fixed.rate_term = calib::TermChoice::on;
  const auto c120 = calib::calibrate_series(input(cal, core::ThermometerKind::frequency), fixed);
  ASSERT_TRUE(c120.ok()) << c120.message;
  const Score s120 = score_bias(c120, plain_fit(thermometer_of(c120, cal), cal, true, false), c120, run);
  print("the same, rate term at a fixed τ = 120 s", c120, s120);
  EXPECT_GT(s120.resotherm, 1.2 * s.resotherm);
}

TEST(Generalisation, RampWithSpikesAndSlipsCountedExactly) {
  const ind::Gyro g = gradient_gyro();
  ind::Glitches gl;
  for (int k = 0; k < 40; ++k) gl.spike_rows.push_back(500 + static_cast<std::size_t>(k) * 1009);
  for (int k = 0; k < 8; ++k) gl.slip_rows.push_back(2000 + static_cast<std::size_t>(k) * 5003);
  const ind::Log cal = ind::simulate(g, chamber_ramps(), no_table, 44400, 1.0, 101, gl);
  const ind::Log run = ind::simulate(g, sine_run(), no_table, 28800, 1.0, 102);
  const auto c = calib::calibrate_series(input(cal, core::ThermometerKind::frequency));
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_EQ(c.outliers.rate, 40u);
  EXPECT_EQ(c.outliers.freq, 32u);  // 8 slips of 4 samples
  EXPECT_EQ(c.outliers.temperature, 0u);
  EXPECT_EQ(c.outliers.rows, 72u);
  const Score s = score_bias(c, plain_fit(thermometer_of(c, cal), cal, true, false), c, run);
  print("ramp, gradient term, 40 spikes + 8 slips", c, s);
  EXPECT_NEAR(c.thermometer.k_hz_per_c / -1.84, 1.0, 0.02);
  EXPECT_LE(s.resotherm / s.floor, 1.3);
}

TEST(Generalisation, DieSensorAndNoReference) {
  ind::Gyro g = gradient_gyro();
  g.gradient_dph_per_c_per_min = 0.0;  // a MEMS part: no resonator gradient
  g.rate_scale = 1.0 / 3600;           // °/s
  g.rate_quantum = 1e-6;
  const ind::Log cal = ind::simulate(g, chamber_ramps(), no_table, 44400, 1.0, 103);
  const ind::Log run = ind::simulate(g, sine_run(), no_table, 28800, 1.0, 104);
  calib::SeriesOptions o;
  o.thermometer = core::ThermometerKind::sensor;
  const auto c = calib::calibrate_series(input(cal, core::ThermometerKind::sensor), o);
  ASSERT_TRUE(c.ok()) << c.message;
  const Score s = score_bias(c, plain_fit(thermometer_of(c, cal), cal, false, false), c, run);
  print("die sensor (°/s)", c, s);
  EXPECT_LE(s.resotherm / s.floor, 1.25);

  const ind::Gyro gn = gradient_gyro();
  const ind::Log caln = ind::simulate(gn, chamber_ramps(), no_table, 44400, 1.0, 105);
  const ind::Log runn = ind::simulate(gn, sine_run(), no_table, 28800, 1.0, 106);
  calib::SeriesOptions on;
  on.thermometer = core::ThermometerKind::none;
  const auto cn = calib::calibrate_series(input(caln, core::ThermometerKind::none), on);
  ASSERT_TRUE(cn.ok()) << cn.message;
  const Score sn = score_bias(cn, plain_fit(thermometer_of(cn, caln), caln, true, false), cn, runn);
  print("no reference (f − f_ref), gradient term", cn, sn);
  EXPECT_LE(sn.resotherm / sn.floor, 1.25);
}

// Scale factor: rate table 0, ±20, ±100 °/s in 3 min steps on the chamber
// ramps; a cubic SF. Scored per table segment of an independent run (the
// chamber sine) as (mean output − Ω)/Ω in ppm, against the true model's.
TEST(Generalisation, ScaleFactorCubicFromRateTable) {
  ind::Gyro g;
  g.sf_ppm[0] = 40, g.sf_ppm[1] = 1.5, g.sf_ppm[2] = -0.03, g.sf_ppm[3] = 4e-4;
  const double levels[] = {0, 72000, -72000, 360000, -360000};  // °/h
  auto table = [&](double t) { return levels[static_cast<std::size_t>(t / 180.0) % 5]; };
  const ind::Log cal = ind::simulate(g, chamber_ramps(), table, 44400, 1.0, 107);
  const ind::Log run = ind::simulate(g, sine_run(), table, 28800, 1.0, 108);
  calib::SeriesInput in = input(cal, core::ThermometerKind::frequency);
  in.ref_rate = cal.ref_rate;
  const auto c = calib::calibrate_series(in);
  ASSERT_TRUE(c.ok()) << c.message;
  std::vector<double> out(run.rate.size());
  calib::compensate_series(calib::compensation_model(c), run.time_s, run.freq_hz, {}, run.rate, out);
  const PlainFit p = plain_fit(thermometer_of(c, cal), cal, false, true);
  const std::vector<double> xr = thermometer_of(c, run);
  double e_model = 0, e_true = 0, e_plain = 0;
  int segments = 0;
  for (std::size_t i = 0; i < run.time_s.size();) {
    std::size_t j = i;
    while (j < run.time_s.size() && run.ref_rate[j] == run.ref_rate[i]) ++j;
    if (run.ref_rate[i] != 0.0 && j - i > 60) {
      double sm = 0, st = 0, sp = 0;
      for (std::size_t k = i + 2; k < j; ++k) {
        sm += out[k];
        st += (run.rate[k] - run.true_bias[k]) / (1.0 + 1e-6 * run.true_sf_ppm[k]);
        const Eigen::RowVectorXd row = plain_row(p, xr, run, k);
        const double bias = (row.head(5) * p.b.head(5))(0);
        const double sf = (row.tail(4) * p.b.tail(4))(0) / (1e-6 * run.ref_rate[k]);
        sp += (run.rate[k] - bias) / (1.0 + 1e-6 * sf);
      }
      const double m = static_cast<double>(j - i - 2), w = run.ref_rate[i];
      const double em = (sm / m - w) / w * 1e6, et = (st / m - w) / w * 1e6, ep = (sp / m - w) / w * 1e6;
      e_model += em * em, e_true += et * et, e_plain += ep * ep;
      ++segments;
    }
    i = j;
  }
  e_model = std::sqrt(e_model / segments), e_true = std::sqrt(e_true / segments), e_plain = std::sqrt(e_plain / segments);
  std::printf("  | scale factor, cubic, 3 min table steps (ppm rms over %d segments) | %.4g | %.4g (%.3f×) | %.4g (%.3f×) | "
              "order %d, SF order %zu, rate term %s, CV %.3g |\n",
              segments, e_true, e_model, e_model / e_true, e_plain, e_plain / e_true, c.bias.order,
              c.scale_factor_ppm.size() - 1, c.rate_term ? "yes" : "no", c.cv_residual);
  EXPECT_GE(c.scale_factor_ppm.size(), 4u);  // the cubic is found
  EXPECT_LE(e_model, 1.5 * e_true);
}

}  // namespace
