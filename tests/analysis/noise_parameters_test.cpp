// IEEE Std 952 Annex C noise parameters (noise_parameters.hpp): analytic
// curves (exact), and simulated gyro noise scored against the truth.
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/support/direct_oadev.hpp"
#include "analysis/support/power_law_noise.hpp"

namespace ra = resotherm::analysis;
namespace rt = resotherm::test;

namespace {

// An octave curve σ(τ) = sqrt(Σ terms) for τ = τ0·2^k.
ra::DeviationResult analytic_curve(double tau0_s, int points, double q, double n, double b, double k, double r) {
  ra::DeviationResult d;
  d.tau0_s = tau0_s;
  for (int i = 0; i < points; ++i) {
    const double tau = tau0_s * std::ldexp(1.0, i);
    const double var = 3 * q * q / (tau * tau) + n * n / tau + 0.664 * 0.664 * b * b + k * k * tau / 3 +
                       r * r * tau * tau / 2;
    d.m.push_back(std::size_t{1} << i);
    d.tau_s.push_back(tau);
    d.deviation.push_back(std::sqrt(var));
    d.n_terms.push_back(1000);
  }
  return d;
}

}  // namespace

TEST(NoiseParameters, UnitConversionOfAPureAngleRandomWalk) {
  // σ(1 s) = 3 °/h on a −½ line: N = 3 (°/h)·√s = 3/60 °/√h = 0.05 °/√h.
  const auto curve = analytic_curve(0.01, 14, 0, 3.0, 0, 0, 0);
  const auto p = ra::read_noise_parameters(curve);
  ASSERT_TRUE(p.angle_random_walk_u_rts.found);
  EXPECT_NEAR(p.angle_random_walk_u_rts.line_value, 3.0, 1e-12);
  EXPECT_NEAR(p.angle_random_walk_u_rts.value, 3.0, 1e-9);
  EXPECT_EQ(p.angle_random_walk_u_rts.points, 14u);
  EXPECT_DOUBLE_EQ(p.angle_random_walk_u_rts.tau_min_s, 0.01);
  EXPECT_FALSE(p.bias_instability_u.found);
  EXPECT_FALSE(p.rate_random_walk_u_per_rts.found);
  const auto d = ra::in_deg_per_hour(p);
  EXPECT_NEAR(d.angle_random_walk_deg_per_rth.value, 0.05, 1e-11);
}

TEST(NoiseParameters, UnitConversionsOfTheOtherTerms) {
  // K: σ(3 s) = K = 0.5 (°/h)/√s = 30 °/h/√h. R: 0.01 (°/h)/s = 36 °/h².
  // Q: 2 (°/h)·s = 2/3600 °.
  ra::NoiseParameters p;
  p.rate_random_walk_u_per_rts.value = 0.5;
  p.rate_ramp_u_per_s.value = 0.01;
  p.quantization_u_s.value = 2;
  p.bias_instability_u.value = 0.7;
  const auto d = ra::in_deg_per_hour(p);
  EXPECT_DOUBLE_EQ(d.rate_random_walk_deg_per_h_per_rth.value, 30);
  EXPECT_DOUBLE_EQ(d.rate_ramp_deg_per_h2.value, 36);
  EXPECT_DOUBLE_EQ(d.quantization_deg.value, 2.0 / 3600);
  EXPECT_DOUBLE_EQ(d.bias_instability_deg_per_h.value, 0.7);
}

TEST(NoiseParameters, AllFiveTermsOfAnExactCurve) {
  // τ 1 ms … 8.6e6 s; neighbouring terms cross at 0.03 s, 10 s, 3000 s and
  // 3e5 s, so each term has its own two to three decades: the combined fit
  // is exact, the slope-line readings are biased by the neighbours by less
  // than 20 % (B's minimum: 25 %).
  const double q = 0.003, n = 0.03, b = 0.01429, k = 3.0e-4, r = 4.47e-7;
  const auto curve = analytic_curve(1e-3, 34, q, n, b, k, r);
  const auto p = ra::read_noise_parameters(curve);
  const ra::ParameterReading* readings[] = {&p.quantization_u_s, &p.angle_random_walk_u_rts, &p.bias_instability_u,
                                            &p.rate_random_walk_u_per_rts, &p.rate_ramp_u_per_s};
  const double truth[] = {q, n, b, k, r};
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(readings[i]->found);
    EXPECT_NEAR(readings[i]->value / truth[i], 1, 1e-6);
    EXPECT_NEAR(readings[i]->line_value / truth[i], 1, i == 2 ? 0.25 : 0.20);
    EXPECT_LT(readings[i]->tau_min_s, readings[i]->tau_max_s);
  }
  // Regions come in the order of their slopes along τ.
  EXPECT_LT(p.quantization_u_s.tau_max_s, p.angle_random_walk_u_rts.tau_min_s);
  EXPECT_LT(p.angle_random_walk_u_rts.tau_max_s, p.bias_instability_u.tau_min_s);
  EXPECT_LT(p.bias_instability_u.tau_max_s, p.rate_random_walk_u_per_rts.tau_min_s);
  EXPECT_LT(p.rate_random_walk_u_per_rts.tau_max_s, p.rate_ramp_u_per_s.tau_min_s);
}

// Simulated rate gyro in °/h at 100 Hz for 5.8 h (2^21 samples): white rate
// (ARW N = 0.005 °/√h), Kasdin flicker (B = 0.5 °/h, level set analytically,
// support/power_law_noise.hpp) and a rate random walk (K = 5 °/h/√h).
// The combined fit must recover each within 10 %. Over 13 seeds the errors
// were N ≤ 0.3 %, B ≤ 1.2 %, K ≤ 9.1 % (K ≈ ±3.5 % r.m.s.: it rests on the
// few long-τ octaves); the seed here is the first of those, not a pick.
TEST(NoiseParameters, RecoversSimulatedWhiteFlickerAndRandomWalk) {
  const std::size_t n = std::size_t{1} << 21;
  const double tau0_s = 0.01;
  const double arw_deg_per_rth = 0.005, bias_deg_per_h = 0.5, rrw_deg_per_h_per_rth = 10;
  const double arw_u_rts = arw_deg_per_rth * 60, rrw_u_per_rts = rrw_deg_per_h_per_rth / 60;
  std::mt19937_64 rng(1);
  std::vector<double> rate = rt::white_noise(n, arw_u_rts / std::sqrt(tau0_s), rng);
  rt::add_to(rate, rt::kasdin_noise(n, -1, bias_deg_per_h * bias_deg_per_h, rng));
  rt::add_to(rate, rt::random_walk(n, rrw_u_per_rts * std::sqrt(tau0_s), rng));

  const auto d = ra::in_deg_per_hour(ra::read_noise_parameters(rt::direct_oadev(rate, tau0_s, 8)));
  ASSERT_TRUE(d.angle_random_walk_deg_per_rth.found);
  ASSERT_TRUE(d.bias_instability_deg_per_h.found);
  ASSERT_TRUE(d.rate_random_walk_deg_per_h_per_rth.found);
  EXPECT_NEAR(d.angle_random_walk_deg_per_rth.value / arw_deg_per_rth, 1, 0.10);
  EXPECT_NEAR(d.bias_instability_deg_per_h.value / bias_deg_per_h, 1, 0.10);
  EXPECT_NEAR(d.rate_random_walk_deg_per_h_per_rth.value / rrw_deg_per_h_per_rth, 1, 0.10);
  // Where each shows: ARW from the first τ, the floor between the
  // ARW/flicker crossing (0.8 s) and the flicker/RRW one (12 s), RRW beyond.
  EXPECT_DOUBLE_EQ(d.angle_random_walk_deg_per_rth.tau_min_s, tau0_s);
  EXPECT_LT(d.angle_random_walk_deg_per_rth.tau_max_s, 1.0);
  EXPECT_GT(d.bias_instability_deg_per_h.tau_min_s, 0.3);
  EXPECT_LT(d.bias_instability_deg_per_h.tau_max_s, 40);
  EXPECT_GT(d.rate_random_walk_deg_per_h_per_rth.tau_min_s, 10);
  EXPECT_GT(d.rate_random_walk_deg_per_h_per_rth.tau_max_s, 600);
  EXPECT_FALSE(d.quantization_deg.found);
  EXPECT_FALSE(d.rate_ramp_deg_per_h2.found);
}

// Quantization (white angle noise of std Q, exactly σ² = 3Q²/τ²) plus a rate
// ramp (σ = Rτ/√2 exactly): both read within 5 %.
TEST(NoiseParameters, RecoversSimulatedQuantizationAndRamp) {
  const std::size_t n = std::size_t{1} << 18;
  const double tau0_s = 0.01, q_u_s = 0.02, ramp_u_per_s = 2e-4;
  std::mt19937_64 rng(7);
  const std::vector<double> angle = rt::white_noise(n + 1, q_u_s, rng);
  std::vector<double> rate(n);
  for (std::size_t i = 0; i < n; ++i)
    rate[i] = (angle[i + 1] - angle[i]) / tau0_s + ramp_u_per_s * tau0_s * static_cast<double>(i);
  const auto p = ra::read_noise_parameters(rt::direct_oadev(rate, tau0_s, 8));
  ASSERT_TRUE(p.quantization_u_s.found);
  ASSERT_TRUE(p.rate_ramp_u_per_s.found);
  EXPECT_NEAR(p.quantization_u_s.value / q_u_s, 1, 0.05);
  EXPECT_NEAR(p.rate_ramp_u_per_s.value / ramp_u_per_s, 1, 0.05);
  EXPECT_FALSE(p.rate_random_walk_u_per_rts.found);
}

TEST(NoiseParameters, RejectsCurvesItCannotRead) {
  ra::DeviationResult d;
  d.tau_s = {1, 2};
  d.deviation = {1, 1};
  EXPECT_THROW(ra::read_noise_parameters(d), resotherm::DataError);
  d.tau_s = {1, 2, 2};
  d.deviation = {1, 1, 1};
  EXPECT_THROW(ra::read_noise_parameters(d), resotherm::DataError);
  d.tau_s = {1, 2, 4};
  d.deviation = {1, 0, 1};
  EXPECT_THROW(ra::read_noise_parameters(d), resotherm::DataError);
  // An overflowed deviation made the local slopes NaN, and the search for
  // each term's run of points looped for ever (`report` hung).
  d.deviation = {1, INFINITY, 1};
  EXPECT_THROW(ra::read_noise_parameters(d), resotherm::DataError);
}

// The slope lines the report draws are the terms' σ(τ) of Annex C.1: N is σ
// at τ = 1 s on its line, K at τ = 3 s, the flicker floor 0.664·B; each
// line's slope is the term's (one decade of τ moves σ by 10^slope).
TEST(NoiseParameters, SlopeLinesAreTheTermsOfAnnexC) {
  EXPECT_DOUBLE_EQ(ra::slope_line_deviation(ra::NoiseTerm::angle_random_walk, 0.05,
                                            ra::reading_tau_s(ra::NoiseTerm::angle_random_walk)), 0.05);
  EXPECT_DOUBLE_EQ(ra::slope_line_deviation(ra::NoiseTerm::rate_random_walk, 0.2,
                                            ra::reading_tau_s(ra::NoiseTerm::rate_random_walk)), 0.2);
  EXPECT_EQ(ra::reading_tau_s(ra::NoiseTerm::bias_instability), 0.0);
  EXPECT_DOUBLE_EQ(ra::slope_line_deviation(ra::NoiseTerm::bias_instability, 2.0, 123.0), 2.0 * 0.664);
  EXPECT_NEAR(ra::bias_instability_floor_factor, std::sqrt(2 * std::log(2.0) / 3.14159265358979), 5e-4);
  for (const ra::NoiseTerm t : ra::noise_terms) {
    const double decade = ra::slope_line_deviation(t, 1.5, 100.0) / ra::slope_line_deviation(t, 1.5, 10.0);
    EXPECT_NEAR(std::log10(decade), ra::log_slope(t), 1e-12) << ra::name(t);
  }
}

// in_deg_per_hour applies deg_per_hour_factor to every term, value and slope-line value alike.
TEST(NoiseParameters, DegPerHourFactorsAreTheConversionsOfInDegPerHour) {
  const ra::ParameterReading r{true, 7.0, 11.0, 1.0, 10.0, 3};
  const ra::NoiseParameters p{r, r, r, r, r};
  const auto d = ra::in_deg_per_hour(p);
  const ra::ParameterReading* converted[] = {&d.quantization_deg, &d.angle_random_walk_deg_per_rth,
                                             &d.bias_instability_deg_per_h, &d.rate_random_walk_deg_per_h_per_rth,
                                             &d.rate_ramp_deg_per_h2};
  for (std::size_t i = 0; i < ra::noise_term_count; ++i) {
    const ra::NoiseTerm t = ra::noise_terms[i];
    EXPECT_DOUBLE_EQ(converted[i]->value, 7.0 * ra::deg_per_hour_factor(t)) << ra::name(t);
    EXPECT_DOUBLE_EQ(converted[i]->line_value, 11.0 * ra::deg_per_hour_factor(t)) << ra::name(t);
  }
  EXPECT_DOUBLE_EQ(ra::deg_per_hour_factor(ra::NoiseTerm::angle_random_walk), 1.0 / 60);
  EXPECT_DOUBLE_EQ(ra::deg_per_hour_factor(ra::NoiseTerm::rate_ramp), 3600.0);
  EXPECT_EQ(ra::deg_per_hour_unit(ra::NoiseTerm::angle_random_walk), "°/√h");
}
