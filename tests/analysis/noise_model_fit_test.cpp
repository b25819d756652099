// The noise model fitted to the whole Allan variance curve
// (noise_model_fit.hpp): analytic curves (exact), simulated white noise
// plus rate random walk scored against the truth, and the coverage of the
// intervals (the 50-seed, 3 h study is bench/noise_fit_coverage_bench.cpp,
// its table in docs/noise-parameters.md).
#include "resotherm/analysis/noise_model_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/support/power_law_noise.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/error.hpp"

namespace ra = resotherm::analysis;
namespace rt = resotherm::test;

namespace {

// Octave curve of the model with coefficients c = (Q², N², B², K², R²).
ra::DeviationResult model_curve(double tau0_s, int points, const std::array<double, 5>& c) {
  ra::DeviationResult d;
  d.tau0_s = tau0_s;
  for (int i = 0; i < points; ++i) {
    const double tau = tau0_s * std::ldexp(1.0, i);
    d.m.push_back(std::size_t{1} << i);
    d.tau_s.push_back(tau);
    d.deviation.push_back(std::sqrt(ra::model_allan_variance(c, tau)));
    d.n_terms.push_back(1000);
  }
  return d;
}

// White rate noise of density n_rts (u·√s) plus a rate random walk k (u/√s).
std::vector<double> white_and_walk(std::size_t n, double tau0_s, double n_rts, double k, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto y = rt::white_noise(n, n_rts / std::sqrt(tau0_s), rng);
  rt::add_to(y, rt::random_walk(n, k * std::sqrt(tau0_s), rng));
  return y;
}

}  // namespace

TEST(NoiseModelFit, TermFormsAreThoseOfIeee952AnnexC) {
  // B's flicker floor: (2 ln2/π)·B² = (0.664·B)² to the three digits IEEE 952 prints.
  EXPECT_NEAR(std::sqrt(ra::unit_allan_variance(ra::NoiseTerm::bias_instability, 7.0)), 0.664, 5e-4);
  EXPECT_DOUBLE_EQ(ra::unit_allan_variance(ra::NoiseTerm::quantization, 2.0), 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(ra::unit_allan_variance(ra::NoiseTerm::angle_random_walk, 4.0), 0.25);
  EXPECT_DOUBLE_EQ(ra::unit_allan_variance(ra::NoiseTerm::rate_random_walk, 3.0), 1.0);  // K read at τ = 3 s
  EXPECT_DOUBLE_EQ(ra::unit_allan_variance(ra::NoiseTerm::rate_ramp, 2.0), 2.0);
  EXPECT_EQ(ra::symbol(ra::NoiseTerm::rate_random_walk), "K");
  EXPECT_EQ(ra::log_slope(ra::NoiseTerm::angle_random_walk), -0.5);
}

TEST(NoiseModelFit, RecoversTheCoefficientsOfAnExactCurve) {
  // Every term present, a noiseless curve: the fit is exact.
  const std::array<double, 5> c{1e-8, 4e-4, 1e-5, 1e-7, 1e-12};
  const auto curve = model_curve(0.01, 20, c);
  const auto fit = ra::fit_noise_model(curve, std::size_t{1} << 22);
  for (std::size_t k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    ASSERT_TRUE(fit.terms[k].fitted);
    EXPECT_NEAR(fit.terms[k].coefficient / c[k], 1.0, 1e-6);
    EXPECT_NEAR(fit.terms[k].value, std::sqrt(c[k]), 1e-6 * std::sqrt(c[k]));
    EXPECT_LE(fit.terms[k].low, fit.terms[k].value);
    EXPECT_GE(fit.terms[k].high, fit.terms[k].value);
  }
  EXPECT_LT(fit.chi2, 1e-12);
  for (std::size_t i = 0; i < curve.tau_s.size(); ++i)
    EXPECT_NEAR(fit.model_deviation[i] / curve.deviation[i], 1.0, 1e-7);
}

TEST(NoiseModelFit, LeavesOutTermsThatAreNotThere) {
  // N and B only: Q, K and R are not fitted, and the support ranges split
  // where N²/τ = (2 ln2/π)·B².
  const std::array<double, 5> c{0, 1e-2, 1e-4, 0, 0};
  const auto fit = ra::fit_noise_model(model_curve(0.01, 22, c), std::size_t{1} << 24);
  EXPECT_FALSE(fit[ra::NoiseTerm::quantization].fitted);
  EXPECT_FALSE(fit[ra::NoiseTerm::rate_random_walk].fitted);
  EXPECT_FALSE(fit[ra::NoiseTerm::rate_ramp].fitted);
  const auto& n = fit[ra::NoiseTerm::angle_random_walk];
  const auto& b = fit[ra::NoiseTerm::bias_instability];
  ASSERT_TRUE(n.fitted && b.fitted);
  const double crossover_s = 1e-2 / (1e-4 * 2 * std::numbers::ln2 / std::numbers::pi);  // 226.6 s
  EXPECT_EQ(n.tau_min_s, 0.01);
  EXPECT_LT(n.tau_max_s, crossover_s);
  EXPECT_GT(b.tau_min_s, crossover_s);
  EXPECT_GT(b.tau_min_s, n.tau_max_s);
  EXPECT_EQ(n.points + b.points, fit.tau_s.size());
}

TEST(NoiseModelFit, RefusesCurvesItCannotFit) {
  EXPECT_THROW(ra::fit_noise_model(model_curve(0.01, 1, {0, 1, 0, 0, 0}), 100), resotherm::DataError);
  auto curve = model_curve(0.01, 6, {0, 1, 0, 0, 0});
  curve.deviation[2] = 0;
  EXPECT_THROW(ra::fit_noise_model(curve, 1000), resotherm::DataError);
}

TEST(NoiseModelFit, CurveMinimumIsTheSmallestPoint) {
  const auto curve = model_curve(0.01, 22, {0, 1e-2, 1e-4, 1e-8, 0});
  const auto m = ra::curve_minimum(curve);
  for (double s : curve.deviation) EXPECT_LE(m.sigma, s);
  EXPECT_EQ(curve.tau_s[m.index], m.tau_s);
  EXPECT_EQ(curve.deviation[m.index], m.sigma);
}

TEST(NoiseModelFit, RecordNeededForRateRandomWalkIsSixteenCrossovers) {
  // Only N besides K: K²τ/3 = N²/τ at τ_c = √3·N/K, and 16·τ_c for three octave points past it.
  const auto fit = ra::fit_noise_model(model_curve(0.01, 14, {0, 1e-4, 0, 0, 0}), std::size_t{1} << 16);
  const double k = 1e-3, n = 1e-2;
  EXPECT_NEAR(ra::record_needed_for_rate_random_walk_s(fit, k), 16 * std::sqrt(3.0) * n / k, 1e-6);
  EXPECT_TRUE(std::isinf(ra::record_needed_for_rate_random_walk_s(fit, 0)));
}

TEST(NoiseModelFit, ThreeAxesOfWhiteNoiseAndRateRandomWalkThreeHoursAt100Hz) {
  // N = 1e-4 rad/s/√Hz, K = 1e-5 rad/s²/√Hz (crossover √3·N/K ≈ 17 s), one seed per axis.
  const double tau0 = 0.01, n_true = 1e-4, k_true = 1e-5;
  const std::size_t n = 3 * 3600 * 100;
  for (std::uint64_t axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    const auto y = white_and_walk(n, tau0, n_true, k_true, 1000 + axis);
    const auto fit = ra::fit_noise_model(ra::deviation(ra::Statistic::oadev, y, tau0), n);
    const auto& fn = fit[ra::NoiseTerm::angle_random_walk];
    const auto& fk = fit[ra::NoiseTerm::rate_random_walk];
    ASSERT_TRUE(fn.fitted && fk.fitted);
    EXPECT_NEAR(fn.value / n_true, 1.0, 0.03);
    EXPECT_NEAR(fk.value / k_true, 1.0, 0.25);
    EXPECT_LE(fn.low, n_true);
    EXPECT_GE(fn.high, n_true);
    EXPECT_LE(fk.low, k_true);
    EXPECT_GE(fk.high, k_true);
    // The intervals are not vacuous: N to better than 1 %, K to better than 40 %.
    EXPECT_LT(fn.high - fn.low, 0.01 * n_true);
    EXPECT_LT(fk.high - fk.low, 0.4 * k_true);
    EXPECT_EQ(fn.tau_min_s, tau0);
    EXPECT_GT(fk.tau_max_s, 1000.0);
  }
}

TEST(NoiseModelFit, IntervalsCoverTheTruthOnShortRecords) {
  // 40 seeds of 20 min at 100 Hz, K raised so that it still shows (crossover
  // ≈ 1.7 s): the 95 % intervals hold the truth in ≥ 90 % of them.
  const double tau0 = 0.01, n_true = 1e-4, k_true = 1e-4;
  const std::size_t n = 20 * 60 * 100;
  const int seeds = 40;
  int n_cover = 0, k_cover = 0;
  for (int s = 0; s < seeds; ++s) {
    const auto y = white_and_walk(n, tau0, n_true, k_true, 77 + static_cast<std::uint64_t>(s));
    const auto fit = ra::fit_noise_model(ra::deviation(ra::Statistic::oadev, y, tau0), n);
    const auto& fn = fit[ra::NoiseTerm::angle_random_walk];
    const auto& fk = fit[ra::NoiseTerm::rate_random_walk];
    n_cover += fn.low <= n_true && n_true <= fn.high;
    k_cover += fk.low <= k_true && k_true <= fk.high;
  }
  EXPECT_GE(n_cover, 36) << n_cover << " of " << seeds;
  EXPECT_GE(k_cover, 36) << k_cover << " of " << seeds;
}

TEST(NoiseModelFit, BiasInstabilityOfFlickerNoise) {
  // Flicker of bias instability B = 1e-3 (Kasdin, q = B²: power_law_noise.hpp) over white noise.
  const double tau0 = 0.01, b_true = 1e-3, n_true = 1e-4;
  const std::size_t n = std::size_t{1} << 20;
  std::mt19937_64 rng(5);
  auto y = rt::kasdin_noise(n, -1, b_true * b_true, rng);
  rt::add_to(y, rt::white_noise(n, n_true / std::sqrt(tau0), rng));
  const auto fit = ra::fit_noise_model(ra::deviation(ra::Statistic::oadev, y, tau0), n);
  const auto& fb = fit[ra::NoiseTerm::bias_instability];
  ASSERT_TRUE(fb.fitted);
  EXPECT_NEAR(fb.value / b_true, 1.0, 0.15);
  EXPECT_GE(fb.points, 3u);
  EXPECT_NEAR(fit[ra::NoiseTerm::angle_random_walk].value / n_true, 1.0, 0.05);
}
