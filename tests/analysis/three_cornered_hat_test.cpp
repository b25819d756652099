// Three-cornered hat on simulated units of known white-FM levels: each
// unit's σ(τ) = σ_unit/√m comes back from the three difference records; a
// unit far quieter than the others may come out negative, and says so.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "resotherm/analysis/three_cornered_hat.hpp"
#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

TEST(ThreeCorneredHat, TheCombinationOfPairwiseVariances) {
  // σ²_a = 1, σ²_b = 4, σ²_c = 9: pairs 5, 13, 10.
  const auto v = hat_variances(5, 13, 10);
  EXPECT_DOUBLE_EQ(v[0], 1);
  EXPECT_DOUBLE_EQ(v[1], 4);
  EXPECT_DOUBLE_EQ(v[2], 9);
  EXPECT_LT(hat_variances(5, 5.2, 0.1)[0], 0);  // inconsistent pairs: negative, not hidden
}

TEST(ThreeCorneredHat, RecoversKnownUnitLevelsFromSimulatedDifferences) {
  const std::size_t n = 200000;
  const double sigma[3] = {1.0, 2.0, 0.5};  // white FM of a, b, c
  std::mt19937_64 rng(13);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> a(n), b(n), c(n), ab(n), bc(n), ca(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 3.0 + sigma[0] * g(rng);
    b[i] = -1.0 + sigma[1] * g(rng);
    c[i] = sigma[2] * g(rng);
    ab[i] = a[i] - b[i];
    bc[i] = b[i] - c[i];
    ca[i] = c[i] - a[i];
  }
  TauSpec taus;
  taus.grid = TauGrid::list;
  taus.tau_s = {0.1, 1.0, 10.0};  // m = 1, 10, 100 at τ0 = 0.1 s
  const auto h = three_cornered_hat(ab, bc, ca, 0.1, taus);
  ASSERT_EQ(h.m.size(), 3u);
  for (std::size_t i = 0; i < h.m.size(); ++i)
    for (int u = 0; u < 3; ++u) {
      const double truth = sigma[u] / std::sqrt(static_cast<double>(h.m[i]));
      // The hat's scatter: that of σ²_ab etc. (edf ≈ N/m), amplified for the
      // quietest unit (its share is small against the others'): 3 % at m = 1
      // to ~25 % for c at m = 100.
      const double tol = (u == 2 ? 0.08 : 0.03) * std::sqrt(static_cast<double>(h.m[i]));
      EXPECT_NEAR(h.deviation[u][i], truth, tol * truth) << "unit " << u << " m " << h.m[i];
      // The unit's own Allan deviation, for comparison: the hat finds it.
    }
  EXPECT_DOUBLE_EQ(h.tau_s[1], 1.0);
  EXPECT_EQ(h.pairs[0].n_terms[0], n - 1);
}

TEST(ThreeCorneredHat, ANegativeEstimateIsReportedAsSuch) {
  // Unit c is 1000x quieter than a and b: its estimate is noise around 0,
  // negative at some τ; the variance keeps its sign and the deviation is NaN.
  const std::size_t n = 20000;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> ab(n), bc(n), ca(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = g(rng), b = g(rng), c = 1e-3 * g(rng);
    ab[i] = a - b;
    bc[i] = b - c;
    ca[i] = c - a;
  }
  const auto h = three_cornered_hat(ab, bc, ca, 1.0);
  bool negative_seen = false;
  for (std::size_t i = 0; i < h.m.size(); ++i)
    if (h.variance[2][i] < 0) {
      negative_seen = true;
      EXPECT_TRUE(std::isnan(h.deviation[2][i]));
    }
  EXPECT_TRUE(negative_seen);
}

TEST(ThreeCorneredHat, RefusesRecordsOfDifferentLengths) {
  const std::vector<double> a(100, 1.0), b(99, 1.0);
  EXPECT_THROW(three_cornered_hat(a, a, b, 1.0), resotherm::DataError);
  EXPECT_THROW(three_cornered_hat(a, a, a, 1.0, {}, Statistic::mtie), resotherm::RequestError);
}

}  // namespace
}  // namespace resotherm::analysis
