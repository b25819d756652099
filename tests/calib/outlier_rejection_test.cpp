#include "resotherm/calib/outlier_rejection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace resotherm::calib;

// A ramp with Gaussian noise: what a clean frequency column looks like.
std::vector<double> clean(std::size_t n, unsigned seed, double noise = 1e-3) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = 3837.0 + 2e-5 * static_cast<double>(i) + 0.01 * std::sin(1e-4 * i) + g(rng);
  return v;
}

TEST(OutlierRejection, CleanLogLosesNoSample) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto v = clean(1'000'000, seed);
    const OutlierScan s = scan_outliers(v);
    EXPECT_EQ(s.count(), 0u) << seed;
    EXPECT_NEAR(s.sigma, 1e-3, 1e-4);
  }
  // A rate-table step is followed exactly by the median: no sample lost.
  std::vector<double> step = clean(20'000, 4, 0.5);
  for (std::size_t i = 10'000; i < step.size(); ++i) step[i] += 3.6e5;
  EXPECT_EQ(scan_outliers(step).count(), 0u);
  // A noiseless chamber profile turning from up to down (σ ≈ 0; the median
  // clips the peak by several steps) loses nothing either.
  std::vector<double> peak(20'000);
  for (std::size_t i = 0; i < peak.size(); ++i)
    peak[i] = 50.0 - std::abs(static_cast<double>(i) - 7200.0) / 120.0;
  EXPECT_EQ(scan_outliers(peak).count(), 0u);
  // A quantised sensor (most samples equal their neighbours) is left alone.
  std::vector<double> q = clean(50'000, 5, 0.004);
  for (double& x : q) x = std::round(x / 0.0078125) * 0.0078125;
  EXPECT_EQ(scan_outliers(q).count(), 0u);
}

TEST(OutlierRejection, PlantedGlitchesCountedExactly) {
  std::vector<double> v = clean(200'000, 7);
  std::size_t planted = 0;
  for (std::size_t k = 0; k < 40; ++k) v[1000 + k * 4001] = 1.8e6, ++planted;            // full-scale words
  for (std::size_t k = 0; k < 8; ++k)
    for (std::size_t j = 0; j < 4; ++j) v[3000 + k * 17011 + j] += 0.05, ++planted;       // slips of 4 samples
  for (std::size_t k = 0; k < 5; ++k) v[7000 + k * 30011] = 0.0, ++planted;              // dropouts to 0
  v[150'000] = NAN, ++planted;
  OutlierScan s = scan_outliers(v);
  EXPECT_EQ(s.spikes, planted);
  EXPECT_EQ(s.stuck, 0u);
  EXPECT_TRUE(s.flagged[1000] && s.flagged[3003] && s.flagged[7000] && s.flagged[150'000]);
  EXPECT_FALSE(s.flagged[999] || s.flagged[3004]);
  // A stuck reading: 30 equal values after a good one, 29 flagged.
  for (std::size_t i = 120'001; i < 120'030; ++i) v[i] = v[120'000];
  s = scan_outliers(v);
  EXPECT_EQ(s.stuck, 29u);
  EXPECT_EQ(s.spikes, planted);
  EXPECT_FALSE(s.flagged[120'000]);
  EXPECT_TRUE(s.flagged[120'001] && s.flagged[120'029]);
}

// A heavy, continuous tail (a board propped by hand) is data, not glitches;
// a glitch far beyond it still is.
TEST(OutlierRejection, ContinuousHeavyTailIsKept) {
  std::mt19937_64 rng(9);
  std::student_t_distribution<double> t3(3.0);
  std::vector<double> v(100'000);
  for (double& x : v) x = 0.2 * t3(rng);
  const OutlierScan s = scan_outliers(v);
  EXPECT_LT(s.count(), 5u);  // at most a sparse gap at the very end of the tail
  v[50'000] = 1e4;
  const OutlierScan g = scan_outliers(v);
  EXPECT_TRUE(g.flagged[50'000]);
}

TEST(OutlierRejection, SessionsAreScannedApart) {
  // Two sessions at different levels with a pause: the first samples of the
  // second are not outliers of a median spanning the pause.
  std::vector<double> t, v;
  for (int i = 0; i < 3000; ++i) t.push_back(0.02 * i), v.push_back(13.0 + 1e-3 * std::sin(i));
  for (int i = 0; i < 3000; ++i) t.push_back(70.0 + 0.02 * i), v.push_back((i < 10 ? 49.3 : 47.8) + 1e-3 * std::sin(i));
  EXPECT_EQ(scan_outliers(v, {}, t).count(), 0u);
  EXPECT_GT(scan_outliers(v).count(), 0u);  // without the time column the median spans the pause
}

TEST(OutlierRejection, InterpolateFlagged) {
  std::vector<double> v{1, 2, 100, 100, 5, 6};
  const std::vector<char> f{0, 0, 1, 1, 0, 0};
  interpolate_flagged(v, f);
  EXPECT_DOUBLE_EQ(v[2], 3.0);
  EXPECT_DOUBLE_EQ(v[3], 4.0);
  std::vector<double> e{9, 1, 2};
  interpolate_flagged(e, std::vector<char>{1, 0, 0});
  EXPECT_DOUBLE_EQ(e[0], 1.0);
}

}  // namespace
