// Dynamic Allan deviation (dynamic_deviation.hpp): each window is the
// deviation of its slice, and a change of noise shows along t.
#include "resotherm/analysis/dynamic_deviation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/support/power_law_noise.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/error.hpp"

namespace ra = resotherm::analysis;
namespace rt = resotherm::test;

TEST(DynamicDeviation, WindowsAreTheirSlicesAndShowAChangeOfNoise) {
  // White noise of σ 1 for 20 000 samples, then σ 2.
  std::mt19937_64 rng(8);
  auto y = rt::white_noise(20000, 1.0, rng);
  const auto louder = rt::white_noise(20000, 2.0, rng);
  y.insert(y.end(), louder.begin(), louder.end());
  const auto d = ra::dynamic_deviation(ra::Statistic::oadev, y, 0.01, 4000, 2000);
  ASSERT_EQ(d.t_centre_s.size(), (40000 - 4000) / 2000 + 1);
  EXPECT_EQ(d.m.back(), 512u);  // octave factors ≤ W/4 = 1000
  EXPECT_DOUBLE_EQ(d.t_centre_s.front(), 20.0);
  for (std::size_t w = 0; w < d.t_centre_s.size(); ++w) {
    ASSERT_EQ(d.deviation[w].size(), d.m.size());
    const auto slice = std::span<const double>(y).subspan(w * 2000, 4000);
    const auto r = ra::deviation(ra::Statistic::oadev, ra::centred_phase(slice, 0.01), d.m);
    for (std::size_t i = 0; i < d.m.size(); ++i) EXPECT_DOUBLE_EQ(d.deviation[w][i], r.deviation[i]);
  }
  EXPECT_NEAR(d.deviation.front()[0], 1.0, 0.05);
  EXPECT_NEAR(d.deviation.back()[0], 2.0, 0.1);
}

TEST(DynamicDeviation, Refusals) {
  const std::vector<double> y(100, 1.0);
  EXPECT_THROW(ra::dynamic_deviation(ra::Statistic::mtie, y, 1, 50, 10), resotherm::RequestError);
  EXPECT_THROW(ra::dynamic_deviation(ra::Statistic::oadev, y, 1, 4, 1), resotherm::RequestError);
  EXPECT_THROW(ra::dynamic_deviation(ra::Statistic::oadev, y, 1, 200, 10), resotherm::DataError);
  EXPECT_THROW(ra::dynamic_deviation(ra::Statistic::oadev, y, 1, 50, 0), resotherm::RequestError);
}
