// The model's terms in the embeddable compensator (docs/model-format.md): the
// causal temperature-rate estimator, the rate term, the scale factor, the
// sensor and no-reference thermometers, clamping. Checked against the
// formulas evaluated by hand (analytic cases).
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "resotherm/core/compensator.hpp"

namespace {

using namespace resotherm::core;

template <typename S>
constexpr bool is_float = std::is_same_v<S, float>;

template <typename Scalar>
class CompensatorTermsTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(CompensatorTermsTest, Scalars);

TYPED_TEST(CompensatorTermsTest, RateEstimatorGivesTheRampSlopeOnceSettled) {
  using S = TypeParam;
  TemperatureRateEstimator<S> est;
  const S a = S(0.02);  // °C/s = 1.2 °C/min
  const S tau = S(60), dt = S(1);
  EXPECT_EQ(est.update(S(5), dt, tau), S(0));  // the first sample: r = 0
  S r = 0;
  for (int i = 1; i <= 2000; ++i) r = est.update(S(5) + a * S(i), dt, tau);
  // The EMA of a ramp lags it by exactly a·τ (discrete: α = Δt/(τ+Δt) gives the
  // same fixed point): r = 60·a.
  EXPECT_NEAR(double(r), 60.0 * 0.02, is_float<S> ? 1e-3 : 1e-9);
}

TEST(CompensatorTerms, RateEstimatorStepFollowsTheRecursionByHand) {
  TemperatureRateEstimator<double> est;
  est.update(10.0, 0.0, 100.0);
  const double r = est.update(11.0, 2.0, 100.0);
  const double xf = 10.0 + 2.0 / 102.0 * 1.0;
  EXPECT_DOUBLE_EQ(est.filtered, xf);
  EXPECT_DOUBLE_EQ(r, 60.0 * (11.0 - xf) / 100.0);
  EXPECT_EQ(est.update(12.0, 1.0, 0.0), 0.0);  // no filter time constant: no rate
}

TYPED_TEST(CompensatorTermsTest, FullModelMatchesTheFormula) {
  using S = TypeParam;
  CompensationModel<S> m;
  m.thermometer = {S(0.05), S(4000)};
  m.bias.count = 2;
  m.bias.coefficients[0] = S(100);
  m.bias.coefficients[1] = S(-2);
  m.rate_term = {S(30), S(120)};
  m.scale_factor.count = 2;
  m.scale_factor.coefficients_ppm[0] = S(50);
  m.scale_factor.coefficients_ppm[1] = S(3);
  m.freq_min_hz = S(3999);
  m.freq_max_hz = S(4003);
  Compensator<S> comp(m);
  TemperatureRateEstimator<double> ref;
  for (int i = 0; i < 500; ++i) {
    const double f = 4000.0 + 0.05 * (0.01 * i);  // T̂ = 0.01·i °C, 0.6 °C/min
    const double s_in = 1000.0 + 7.0 * std::sin(0.01 * i);
    const auto out = comp(S(f), S(s_in), S(i == 0 ? 0 : 1));
    const double x = (f - 4000.0) / 0.05;
    const double r = ref.update(x, 1.0, 120.0);
    const double sf = 1.0 + 1e-6 * (50.0 + 3.0 * x);
    const double expect = (s_in - (100.0 - 2.0 * x) - 30.0 * r) / sf;
    ASSERT_NEAR(double(out.rate), expect, is_float<S> ? 0.05 : 1e-9) << i;
    ASSERT_NEAR(double(out.scale_factor), sf, 1e-6);
  }
  EXPECT_NEAR(double(comp(S(4000.0 + 0.05 * 5.0), S(0), S(1)).temp_rate), 0.6, is_float<S> ? 0.1 : 0.01);
}

TYPED_TEST(CompensatorTermsTest, SensorThermometerIgnoresTheFrequencyAndJudgesRangeOnX) {
  using S = TypeParam;
  CompensationModel<S> m;
  m.thermometer.kind = ThermometerKind::sensor;
  m.bias.count = 2;
  m.bias.coefficients[0] = S(0.5);
  m.bias.coefficients[1] = S(0.01);
  m.x_min = S(-10);
  m.x_max = S(50);
  Compensator<S> comp(m);
  auto a = comp.apply(S(0), S(20), S(0.7), S(0));
  EXPECT_NEAR(double(a.rate), 0.7 - 0.7, 1e-6);
  EXPECT_TRUE(a.in_range);
  EXPECT_EQ(a.temp_c, S(20));
  auto b = comp.apply(S(1e6), S(60), S(0), S(0));
  EXPECT_FALSE(b.in_range);
  EXPECT_NEAR(double(b.rate), -(0.5 + 0.6), 1e-5);  // extrapolated
  EXPECT_EQ(comp.out_of_range(), 1u);
}

TYPED_TEST(CompensatorTermsTest, NoReferenceUsesFrequencyOffsetAndClampHoldsTheEnd) {
  using S = TypeParam;
  CompensationModel<S> m;
  m.thermometer.kind = ThermometerKind::none;
  m.thermometer.freq_ref_hz = S(3838);
  m.bias.count = 2;
  m.bias.coefficients[0] = S(10);
  m.bias.coefficients[1] = S(-700);  // °/h per Hz
  m.freq_min_hz = S(3837);
  m.freq_max_hz = S(3839);
  m.x_min = S(-1);
  m.x_max = S(1);
  Compensator<S> comp(m, OutOfRangePolicy::clamp);
  auto a = comp(S(3838.5), S(0));
  EXPECT_NEAR(double(a.x), 0.5, 1e-3);
  EXPECT_NEAR(double(a.rate), -(10.0 - 350.0), 0.2);
  EXPECT_EQ(a.temp_c, S(0));
  auto b = comp(S(3840), S(0));  // x = 2 Hz, clamped to 1
  EXPECT_FALSE(b.in_range);
  EXPECT_EQ(b.x, S(1));
  EXPECT_NEAR(double(b.rate), -(10.0 - 700.0), 1e-3);
}

}  // namespace
