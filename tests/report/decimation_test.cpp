// Decimation keeps what the eye needs: every extreme (min/max envelope) and
// the τ-averages of the bias-stability definition.
#include "resotherm/report/decimation.hpp"
#include "resotherm/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

using namespace resotherm::report;

namespace {
std::vector<double> iota_vector(std::size_t n) {
  std::vector<double> v(n);
  std::iota(v.begin(), v.end(), 0.0);
  return v;
}
}  // namespace

TEST(MinMaxEnvelope, KeepsASingleSpikeAndTheGlobalExtremes) {
  const std::size_t n = 1'000'003;  // not a multiple of the bucket count
  std::vector<double> x = iota_vector(n), y(n, 0.0);
  y[123'457] = 9.5;    // one-sample spike
  y[999'999] = -4.25;  // and a dip near the end
  const Envelope e = min_max_envelope(x, y, 1000);
  ASSERT_EQ(e.size(), 1000u);
  EXPECT_EQ(*std::max_element(e.y_max.begin(), e.y_max.end()), 9.5);
  EXPECT_EQ(*std::min_element(e.y_min.begin(), e.y_min.end()), -4.25);
  // The spike sits in the bucket covering its sample: bucket b spans [b·n/1000, (b+1)·n/1000).
  const std::size_t b = 123'457 * 1000 / n;
  EXPECT_EQ(e.y_max[b], 9.5);
  EXPECT_EQ(e.y_max[b + 1], 0.0);
}

TEST(MinMaxEnvelope, BucketXIsTheMeanOfItsSamplesAndBucketsCoverEverything) {
  std::vector<double> x = iota_vector(10), y = iota_vector(10);
  const Envelope e = min_max_envelope(x, y, 3);  // buckets [0,3) [3,6) [6,10)
  ASSERT_EQ(e.size(), 3u);
  EXPECT_DOUBLE_EQ(e.x[0], 1.0);
  EXPECT_DOUBLE_EQ(e.x[1], 4.0);
  EXPECT_DOUBLE_EQ(e.x[2], 7.5);
  EXPECT_EQ(e.y_min[2], 6.0);
  EXPECT_EQ(e.y_max[2], 9.0);
}

TEST(MinMaxEnvelope, FewerSamplesThanBucketsGivesOneBucketPerSample) {
  std::vector<double> x = {1, 2}, y = {5, 6};
  const Envelope e = min_max_envelope(x, y, 100);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e.y_min[1], 6.0);
  EXPECT_THROW(min_max_envelope(x, y, 0), resotherm::RequestError);
  std::vector<double> shorter = {1};
  EXPECT_THROW(min_max_envelope(x, shorter, 10), resotherm::DataError);
}

TEST(BlockAverages, AreTheMeansOfWholeWindowsAndDropThePartialOne) {
  std::vector<double> x = iota_vector(11), y = iota_vector(11);
  for (auto& v : y) v *= 2.0;
  const Series s = block_averages(x, y, 5);  // windows [0,5) [5,10); sample 10 dropped
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.x[0], 2.0);
  EXPECT_DOUBLE_EQ(s.y[0], 4.0);
  EXPECT_DOUBLE_EQ(s.x[1], 7.0);
  EXPECT_DOUBLE_EQ(s.y[1], 14.0);
}

TEST(BlockAverager, StreamedGivesTheSameAveragesAsBlockAverages) {
  std::vector<double> x = iota_vector(1003), y(1003);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::sin(0.01 * static_cast<double>(i * i));
  BlockAverager a(7);
  for (std::size_t i = 0; i < x.size(); ++i) a.add(x[i], y[i]);
  const Series whole = block_averages(x, y, 7);
  ASSERT_EQ(a.averages().size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.averages().x[i], whole.x[i]);
    EXPECT_DOUBLE_EQ(a.averages().y[i], whole.y[i]);
  }
  EXPECT_THROW(BlockAverager(0), resotherm::RequestError);
}

TEST(StrideSample, KeepsAtMostTheRequestedPointsStartingWithTheFirst) {
  std::vector<double> x = iota_vector(10'001), y = iota_vector(10'001);
  const Series s = stride_sample(x, y, 1000);
  EXPECT_LE(s.size(), 1000u);
  EXPECT_GE(s.size(), 900u);
  EXPECT_EQ(s.x.front(), 0.0);
  const Series all = stride_sample(x, y, 20'000);
  EXPECT_EQ(all.size(), x.size());
}
