#include "resotherm/firmware/float_reexpansion.hpp"

#include <gtest/gtest.h>

#include "firmware_test_support.hpp"

namespace {

using namespace fwtest;

TEST(Reexpand, MatchesTheAnalyticShift) {
  // p(x) = 1 + 2x + 3x², x = 2 + u/2: 17 + 7u + 0.75u² (all exact in binary).
  const auto a = reexpand({1.0L, 2.0L, 3.0L}, 2.0L, 0.5L);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], 17.0L);
  EXPECT_EQ(a[1], 7.0L);
  EXPECT_EQ(a[2], 0.75L);
  EXPECT_TRUE(reexpand({}, 1.0L, 1.0L).empty());
}

TEST(FloatProgram, ReferenceIsTheCentreOfTheRange) {
  const ExportModel m = paper_gyro();
  const FloatProgram p = make_float_program(m);
  EXPECT_DOUBLE_EQ(p.input_ref, 0.5 * (m.range_min + m.range_max));
  EXPECT_NEAR(static_cast<double>(p.x_ref), 20.0, 1e-9);  // centre of −10 .. 50 °C
  // q at the reference is the constant term.
  EXPECT_NEAR(p.bias[0], 1474.6 - 36.77 * 20.0 - 0.249 * 400.0, 1e-3);
}

// Why the re-expansion: T̂ formed in float from the absolute frequency loses
// up to ~0.1 °/h on the paper's gyro; the re-expanded path stays far
// below 0.01 °/h (the bound the float path is held to).
TEST(FloatProgram, PaperGyroFloatErrorIsFarBelowAHundredthDegreePerHour) {
  const ExportModel m = paper_gyro();
  const FloatProgram p = make_float_program(m);
  const FloatErrorReport r = float_error_sweep(m, p, 1u << 20);
  EXPECT_LT(r.max_abs_error, 1e-3);
  EXPECT_GT(r.max_abs_error, 0.0);
  double naive = 0.0;
  const float f0 = static_cast<float>(m.f0_hz), k = static_cast<float>(m.k_hz_per_c);
  for (int i = 0; i <= 100000; ++i) {
    const double f = m.range_min + (m.range_max - m.range_min) * i / 100000.0;
    const float t = (static_cast<float>(f) - f0) / k;
    const float qf = (-0.249f * t + -36.77f) * t + 1474.6f;
    naive = std::max(naive, std::fabs(static_cast<double>(-qf) - static_cast<double>(compensate_exact(m, f, 0.0L))));
  }
  EXPECT_GT(naive, 0.05);
  std::printf("[measured] paper gyro float path: re-expanded %.3g °/h, naive (T from float f) %.3g °/h\n",
              r.max_abs_error, naive);
}

TEST(FloatProgram, NegativeKAndScaleFactorAndSensorKinds) {
  EXPECT_LT(float_error_sweep(five_khz_negative_k(), make_float_program(five_khz_negative_k()), 1u << 20).max_abs_error, 2e-3);
  ExportModel s;
  s.kind = ThermometerKind::sensor;
  s.bias_coefficients = {0.02, -1.5e-3, 4e-5};
  s.scale_factor_ppm = {120.0, -35.0, 0.4};
  s.rate_unit = {resotherm::core::RateUnit::deg_per_s, {}};
  s.range_min = -20.0;
  s.range_max = 70.0;
  const FloatProgram p = make_float_program(s);
  EXPECT_EQ(p.scale.size(), 3u);
  EXPECT_LT(float_error_sweep(s, p, 1u << 20).max_abs_error, 1e-7);  // °/s; the values are ~0.1 °/s
  // With a rate input the scale factor divides: compare one point with the exact model.
  const float out = compensate_f32(p, 55.0f, 100.0f);
  const long double exact = compensate_exact(s, 55.0L, 100.0L);
  EXPECT_NEAR(out, static_cast<double>(exact), 2e-5);
  EXPECT_GT(std::fabs(static_cast<double>(exact) - 100.0), 1e-3);  // the scale factor did something
}

// The causal rate estimator (core/temperature_rate.hpp): on a steady ramp x = a·t, r settles to 60·a per
// minute; the float lag form gives the same within float precision.
TEST(RateTerm, SteadyRampGivesSixtyTimesTheSlope) {
  ExportModel m;
  m.kind = ThermometerKind::sensor;
  m.bias_coefficients = {};
  m.rate_term = RateTerm{1.0, 30.0};
  m.rate_unit = {resotherm::core::RateUnit::deg_per_h, {}};
  m.range_min = 0.0;
  m.range_max = 60.0;
  const FloatProgram p = make_float_program(m);
  DoubleRateState s64;
  FloatRateState s32;
  const double dt = 0.5, a = 2.0 / 60.0;  // 2 °C/min
  init_rate_state_f64(m, s64, dt);
  init_rate_state_f32(p, s32, static_cast<float>(dt));
  double out64 = 0.0;
  float out32 = 0.0f;
  for (int i = 0; i < 4000; ++i) {
    const double t = 10.0 + a * dt * i;
    out64 = compensate_step_f64(m, s64, t, 0.0);
    out32 = compensate_step_f32(p, s32, static_cast<float>(t), 0.0f);
    if (i == 0) {
      EXPECT_EQ(out64, 0.0);  // r = 0 on the first sample
    }
  }
  EXPECT_NEAR(out64, -2.0, 1e-9);
  EXPECT_NEAR(out32, -2.0, 2e-3);
}

TEST(Validate, RefusesWhatCannotBeEvaluated) {
  ExportModel m = paper_gyro();
  m.k_hz_per_c = 0.0;
  EXPECT_THROW(make_float_program(m), ExportError);
  m = paper_gyro();
  m.range_max = m.range_min;
  EXPECT_THROW(make_float_program(m), ExportError);
  m = paper_gyro();
  m.rate_term = RateTerm{1.0, 0.0};
  EXPECT_THROW(make_float_program(m), ExportError);
  m = paper_gyro();
  m.bias_coefficients = {1e39, 1.0};  // overflows float
  EXPECT_THROW(make_float_program(m), ExportError);
}

}  // namespace
