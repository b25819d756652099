// workflow::check_noise_axis: the warnings of `resotherm noise` on exact
// model curves (the term, how many τ points, how long a record).
#include "resotherm/workflow/noise_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace ra = resotherm::analysis;
namespace rw = resotherm::workflow;

namespace {

// An axis in °/s whose curve is the model c = (Q², N², B², K², R²) on
// octave τ = 0.01·2^k, k < points, from a record of 4·τ_max.
rw::NoiseAxis model_axis(const std::array<double, 5>& c, int points) {
  rw::NoiseAxis axis;
  axis.column = "gx_dps";
  axis.unit = {resotherm::core::RateUnit::deg_per_s, {}};
  axis.rad_s_per_unit = 3.14159265358979323846 / 180;
  axis.tau0_s = 0.01;
  axis.n_samples = std::size_t{4} << (points - 1);
  for (int k = 0; k < points; ++k) {
    const double tau = 0.01 * std::ldexp(1.0, k);
    axis.curve.m.push_back(std::size_t{1} << k);
    axis.curve.tau_s.push_back(tau);
    axis.curve.deviation.push_back(std::sqrt(ra::model_allan_variance(c, tau)));
    axis.curve.n_terms.push_back(axis.n_samples - 2 * axis.curve.m.back() + 1);
  }
  axis.curve.tau0_s = 0.01;
  axis.fit = ra::fit_noise_model(axis.curve, axis.n_samples);
  axis.slope_line = ra::read_noise_parameters(axis.curve);
  axis.psd_density = std::numeric_limits<double>::quiet_NaN();
  return axis;
}

bool has_warning(const rw::NoiseAxis& axis, const std::string& start, const std::string& part = "") {
  for (const auto& w : axis.warnings)
    if (w.rfind(start, 0) == 0 && w.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(NoiseAnalysis, BiasInstabilityFromTwoPointsIsWarned) {
  // N = 0.01, B with its crossover N²/τ = (2 ln2/π)B² at τ ≈ 30 s: B holds the last two octaves (41 s, 82 s).
  const double b2 = 1e-4 / (2 * std::log(2.0) / 3.14159265358979323846 * 30);
  auto axis = model_axis({0, 1e-4, b2, 0, 0}, 14);
  rw::check_noise_axis(axis, 0.95);
  ASSERT_EQ((*axis.fit)[ra::NoiseTerm::bias_instability].points, 2u);
  EXPECT_TRUE(has_warning(axis, "B (bias instability) rests on 2 tau points", "fewer than 3"));
}

TEST(NoiseAnalysis, RateRandomWalkOnTooFewPointsSaysHowLongARecordItNeeds) {
  // N = 0.01, K with its crossover √3·N/K = 50 s: K holds only the last octave (82 s).
  const double k = std::sqrt(3.0) * 0.01 / 50;
  auto axis = model_axis({0, 1e-4, 0, k * k, 0}, 14);
  rw::check_noise_axis(axis, 0.95);
  const auto& fk = (*axis.fit)[ra::NoiseTerm::rate_random_walk];
  ASSERT_EQ(fk.points, 1u);
  // Three octave points past τ_c ≈ 50 s (support share ½): a record of 16·τ_c = 800 s.
  EXPECT_TRUE(has_warning(axis, "K (rate random walk) rests on 1 tau point", "a record of at least 800 s"));
}

TEST(NoiseAnalysis, AbsentRateRandomWalkAndAgreeingTermsAreSaidOnce) {
  auto axis = model_axis({0, 1e-4, 0, 0, 0}, 14);
  rw::check_noise_axis(axis, 0.95);
  EXPECT_TRUE(has_warning(axis, "K (rate random walk) does not show", "record longer than"));
  // An exact −½ line: the slope line and the fit agree, no other warning.
  EXPECT_EQ(axis.warnings.size(), 1u) << axis.warnings.front();
  ASSERT_FALSE(axis.slope_lines.empty());
  EXPECT_EQ(axis.slope_lines.front().term, ra::NoiseTerm::angle_random_walk);
}
