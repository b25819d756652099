// Welch PSD (welch_psd.hpp): the scale (Parseval), a white-noise density,
// a tone at its bin, and the refusals.
#include "resotherm/analysis/welch_psd.hpp"
#include "resotherm/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/support/power_law_noise.hpp"

namespace ra = resotherm::analysis;
namespace rt = resotherm::test;

TEST(WelchPsd, WhiteNoiseHasItsDensityAndIntegratesToTheVariance) {
  // N = 2e-3 u/√Hz at 200 Hz: sample σ = N·√200, one-sided level 2N².
  std::mt19937_64 rng(4);
  const double rate = 200, n = 2e-3;
  const auto y = rt::white_noise(1 << 18, n * std::sqrt(rate), rng);
  const auto s = ra::welch_psd(y, rate, {.segment = 1024});
  EXPECT_EQ(s.segment, 1024u);
  EXPECT_EQ(s.psd.size(), 513u);
  EXPECT_EQ(s.segments, (y.size() - 1024) / 512 + 1);
  EXPECT_DOUBLE_EQ(s.resolution_hz, rate / 1024);
  EXPECT_DOUBLE_EQ(s.frequency_hz.back(), rate / 2);
  EXPECT_NEAR(ra::white_density(s, 10, 90) / n, 1.0, 0.01);
  // Parseval: Σ S·Δf is the variance (a white record: within its own scatter).
  double power = 0;
  for (double p : s.psd) power += p * s.resolution_hz;
  EXPECT_NEAR(power / (n * n * rate), 1.0, 0.01);
  EXPECT_TRUE(std::isnan(ra::white_density(s, 300, 400)));
}

TEST(WelchPsd, ToneLandsInItsBinWithItsPower) {
  // A = 0.3 at 12.5 Hz (bin 64 of 512 at 100 Hz): its power A²/2 lies in the bins around it (Hann: 3 bins).
  const double rate = 100, a = 0.3, f = 12.5;
  std::vector<double> y(1 << 14);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = 5.0 + a * std::sin(2 * std::numbers::pi * f * static_cast<double>(i) / rate);
  const auto s = ra::welch_psd(y, rate, {.segment = 512});
  std::size_t peak = 0;
  for (std::size_t k = 1; k < s.psd.size(); ++k)
    if (s.psd[k] > s.psd[peak]) peak = k;
  EXPECT_EQ(peak, 64u);
  double power = 0;
  for (std::size_t k = peak - 2; k <= peak + 2; ++k) power += s.psd[k] * s.resolution_hz;
  EXPECT_NEAR(power / (a * a / 2), 1.0, 1e-9);
  EXPECT_LT(s.psd[0], 1e-20);  // the mean (5.0) removed per segment
}

TEST(WelchPsd, DefaultSegmentAndRefusals) {
  const std::vector<double> y(10000, 1.0);
  EXPECT_EQ(ra::welch_psd(y, 10).segment, 1024u);  // largest power of two ≤ N/8
  EXPECT_THROW(ra::welch_psd(y, 0), resotherm::DataError);
  EXPECT_THROW(ra::welch_psd(y, 10, {.segment = 3}), resotherm::RequestError);
  EXPECT_THROW(ra::welch_psd(y, 10, {.segment = 20000}), resotherm::DataError);
}
