#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/error.hpp"
#include "analysis/stable32_reference.hpp"

namespace resotherm::analysis {
namespace {

TEST(BiasStability, AtOneSampleWindowsItIsTheSampleSdOfTheNbsSuite) {
  // NIST SP 1065's NBS 1000-point table: standard deviation (sample) 2.884664e-01.
  const auto y = test::nbs_1000_point();
  const auto b = bias_stability(y, 1.0, {.tau_s = 1.0});
  EXPECT_NEAR(b.stability, 2.884664e-01, 0.5e-6);
  EXPECT_EQ(b.n_windows, 1000u);
}

TEST(BiasStability, AlternatingWindowMeansGiveTheirSampleSd) {
  // 0.1 s samples, 10 s windows of constant ±1 around a 1e6 bias: 7 windows,
  // means +1,−1,…,+1 (mean 1/7); 5 samples left over are not used.
  std::vector<double> y;
  for (int w = 0; w < 7; ++w)
    for (int i = 0; i < 100; ++i) y.push_back(1e6 + (w % 2 == 0 ? 1.0 : -1.0));
  for (int i = 0; i < 5; ++i) y.push_back(1e6);
  const auto b = bias_stability(y, 0.1);
  EXPECT_EQ(b.samples_per_window, 100u);
  EXPECT_EQ(b.n_windows, 7u);
  EXPECT_EQ(b.n_samples, 705u);
  EXPECT_DOUBLE_EQ(b.tau_s, 10.0);
  const double mu = 1.0 / 7.0;
  const double ss = 4 * (1 - mu) * (1 - mu) + 3 * (1 + mu) * (1 + mu);
  EXPECT_NEAR(b.stability, std::sqrt(ss / 6.0), 1e-12);
  EXPECT_NEAR(b.mean, 1e6 + 100.0 / 705.0, 1e-9);
}

TEST(BiasStability, NeedsTwoWindows) {
  std::vector<double> y(15, 1.0);
  EXPECT_THROW(bias_stability(y, 1.0), resotherm::DataError);  // one 10 s window
  EXPECT_NO_THROW(bias_stability(y, 1.0, {.tau_s = 7.0}));
  EXPECT_THROW(bias_stability(y, 1.0, {.tau_s = 0.2}), resotherm::DataError);
  EXPECT_THROW(bias_stability(y, 0.0), resotherm::DataError);
}

// τ ≤ 0 is a request that cannot be met; a record too short or too coarse
// for τ is bad data. The messages are the command's, byte for byte.
TEST(BiasStability, TellsARequestFromARecordThatCannotGiveIt) {
  const std::vector<double> y(15, 1.0);
  for (double tau_s : {0.0, -1.0, std::nan("")}) {
    try {
      (void)bias_stability(y, 1.0, {.tau_s = tau_s});
      ADD_FAILURE() << "accepted tau " << tau_s;
    } catch (const resotherm::RequestError& e) {
      EXPECT_STREQ(e.what(), "tau must be > 0 s");
    }
  }
  try {
    (void)bias_stability(y, 1.0);
    ADD_FAILURE() << "accepted one window";
  } catch (const resotherm::DataError& e) {
    EXPECT_STREQ(e.what(), "bias stability at tau = 10 s needs at least 2 windows; the record has 15 samples at tau0 = 1 s");
  }
  try {
    (void)bias_stability(y, 1.5, {.tau_s = 0.5});
    ADD_FAILURE() << "accepted tau below the sample interval";
  } catch (const resotherm::DataError& e) {
    EXPECT_STREQ(e.what(), "tau = 0.5 s is shorter than the sample interval 1.5 s");
  }
}

}  // namespace
}  // namespace resotherm::analysis
