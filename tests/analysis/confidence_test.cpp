// Equivalent degrees of freedom and χ² intervals (confidence.hpp), held to
// published χ² tables and to Stable32's 68.3 % bounds.
#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/total_edf.hpp"
#include "resotherm/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/support/stable32_chi2.hpp"
#include "analysis/support/stable32_rows.hpp"

namespace ra = resotherm::analysis;
namespace rt = resotherm::test;

namespace {

struct Stable32Case {
  const char* file;
  ra::VarianceKind kind;
  std::size_t n_phase;  // PHASE.DAT: 1001 phase points; OCXO: 19 982 rates + 1
};

// Which GR variance each Stable32 table is (the file names the statistic).
const Stable32Case stable32_cases[] = {
    {"phasedat/phase_dat_adev_octave.txt", {2, false, false}, 1001},
    {"phasedat/phase_dat_oadev_octave.txt", {2, true, false}, 1001},
    {"phasedat/phase_dat_mdev_octave.txt", {2, true, true}, 1001},
    {"phasedat/phase_dat_tdev_octave.txt", {2, true, true}, 1001},
    {"phasedat/phase_dat_hdev_octave.txt", {3, false, false}, 1001},
    {"phasedat/phase_dat_ohdev_octave.txt", {3, true, false}, 1001},
    {"ocxo/adev_octave.txt", {2, false, false}, 19983},
    {"ocxo/oadev_octave.txt", {2, true, false}, 19983},
    {"ocxo/mdev_octave.txt", {2, true, true}, 19983},
    {"ocxo/tdev_octave.txt", {2, true, true}, 19983},
    {"ocxo/hdev_octave.txt", {3, false, false}, 19983},
    {"ocxo/ohdev_octave.txt", {3, true, false}, 19983},
};

double rel(double a, double b) { return a / b - 1; }

// Stable32 prints 5 significant digits: Sigma (our input) and each bound
// carry up to 5e-5 relative rounding each, so 1.5e-4 is the floor. For
// edf ≤ 100 Stable32 iterates its χ² quantile to about 4 digits, which
// shows as a residual growing with the interval's width: we allow 1e-4 of
// |bound/σ − 1| on top (observed worst: 1.9e-4 at edf 3.6, bound/σ = 1.74).
// The confidence is stable32_confidence = erf(1/√2): with the printed 0.683
// the worst residual would be 5.6e-4 and this test would fail.
double bound_tolerance(double bound, double sigma) { return 1.5e-4 + 1e-4 * std::abs(bound / sigma - 1); }

}  // namespace

TEST(Chi2Quantile, MatchesPublishedTables) {
  // NIST/SEMATECH e-Handbook §1.3.6.7.4 (critical values of χ²), 3 decimals.
  struct Entry {
    double p, dof, value;
  };
  const Entry table[] = {{0.95, 1, 3.841},   {0.99, 1, 6.635},    {0.05, 10, 3.940},  {0.95, 10, 18.307},
                         {0.025, 5, 0.831},  {0.975, 5, 12.833},  {0.99, 30, 50.892}, {0.05, 100, 77.929},
                         {0.95, 100, 124.342}};
  for (const auto& e : table) EXPECT_NEAR(ra::chi2_quantile(e.p, e.dof), e.value, 5e-4) << e.p << " " << e.dof;
}

TEST(Chi2Quantile, TwoDegreesOfFreedomIsExponential) {
  // χ²(2) is exponential with mean 2: quantile −2·ln(1 − p), also for
  // the non-integer neighbourhood's continuity.
  for (double p : {0.01, 0.1587, 0.5, 0.8413, 0.99})
    EXPECT_NEAR(ra::chi2_quantile(p, 2), -2 * std::log1p(-p), 1e-12 * (1 - 2 * std::log1p(-p)));
  EXPECT_LT(ra::chi2_quantile(0.5, 2.0), ra::chi2_quantile(0.5, 2.01));
}

TEST(Chi2Interval, BracketsSigmaAndShrinksWithEdf) {
  const auto wide = ra::chi2_interval(1.0, 5);
  const auto narrow = ra::chi2_interval(1.0, 500);
  EXPECT_LT(wide.low, narrow.low);
  EXPECT_LT(narrow.low, 1.0);
  EXPECT_GT(narrow.high, 1.0);
  EXPECT_GT(wide.high, narrow.high);
  // Large edf: σ·(1 ± z/√(2·edf)), z = 1 for the default (±1σ) confidence.
  const auto big = ra::chi2_interval(1.0, 1e6);
  EXPECT_NEAR(big.high - 1, 1.0 / std::sqrt(2e6), 2e-6);
  EXPECT_NEAR(1 - big.low, 1.0 / std::sqrt(2e6), 2e-6);
  EXPECT_THROW(ra::chi2_interval(1.0, 10, 1.0), resotherm::RequestError);
}

// Our edf (GR) + exact χ² quantiles against every bound Stable32 printed,
// with Stable32's own Sigma and Alpha as input. Where edf > 100 Stable32
// uses an approximate χ² quantile (A&S 26.4.17 with a mistyped A&S 26.2.22,
// support/stable32_chi2.hpp): we assert that emulating it reproduces the
// bounds to print precision — the edf are then right — and that the exact
// quantile differs from Stable32 by less than 5e-4 relative (observed
// worst 4.2e-4), the size of Stable32's approximation error.
TEST(Stable32Bounds, EdfAndIntervalsMatchEveryTable) {
  int rows = 0;
  double worst_exact = 0;
  for (const auto& c : stable32_cases) {
    for (const auto& row : rt::read_stable32_rows(c.file)) {
      ++rows;
      SCOPED_TRACE(std::string(c.file) + " m=" + std::to_string(row.m));
      const double edf = ra::equivalent_dof(c.kind, row.alpha, row.m, c.n_phase);
      const auto exact = ra::chi2_interval(row.sigma, edf, ra::stable32_confidence);
      if (edf <= 100) {
        EXPECT_NEAR(rel(exact.low, row.min_sigma), 0, bound_tolerance(row.min_sigma, row.sigma));
        EXPECT_NEAR(rel(exact.high, row.max_sigma), 0, bound_tolerance(row.max_sigma, row.sigma));
        continue;
      }
      const double tail = (1 - ra::stable32_confidence) / 2;
      const double low = row.sigma * std::sqrt(edf / rt::stable32_chi2_quantile_large_edf(1 - tail, edf));
      const double high = row.sigma * std::sqrt(edf / rt::stable32_chi2_quantile_large_edf(tail, edf));
      EXPECT_NEAR(rel(low, row.min_sigma), 0, 1e-4);  // observed worst 5.9e-5
      EXPECT_NEAR(rel(high, row.max_sigma), 0, 1e-4);
      worst_exact = std::max({worst_exact, std::abs(rel(exact.low, row.min_sigma)),
                              std::abs(rel(exact.high, row.max_sigma))});
    }
  }
  EXPECT_EQ(rows, 6 * 8 + 4 * 13 + 2 * 12);
  EXPECT_LT(worst_exact, 5e-4);
  EXPECT_GT(worst_exact, 1.5e-4) << "Stable32's large-edf approximation should show";
}

TEST(EquivalentDof, CurveUsesTheStatisticsKindAndRateCount) {
  // PHASE.DAT overlapping ADEV rows through the DeviationResult API: 1000
  // rate samples (1001 phase points), α = 0.
  const auto rows = rt::read_stable32_rows("phasedat/phase_dat_oadev_octave.txt");
  ra::DeviationResult dev;
  dev.statistic = ra::Statistic::oadev;
  for (const auto& r : rows) {
    dev.m.push_back(r.m);
    dev.tau_s.push_back(r.tau_s);
    dev.deviation.push_back(r.sigma);
    dev.n_terms.push_back(r.n_terms);
  }
  const std::vector<int> alpha(rows.size(), 0);
  const auto curve = ra::confidence_intervals(dev, alpha, 1000);
  ASSERT_EQ(curve.edf.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_DOUBLE_EQ(curve.edf[i], ra::equivalent_dof(ra::VarianceKind{2, true, false}, 0, rows[i].m, 1001));
    EXPECT_LT(curve.ci_low[i], rows[i].sigma);
    EXPECT_GT(curve.ci_high[i], rows[i].sigma);
  }
  // α = −3 is invalid for the Allan family (α + 2d ≤ 1): clamped to −2.
  const std::vector<int> too_low(rows.size(), -3);
  const auto clamped = ra::confidence_intervals(dev, too_low, 1000);
  EXPECT_DOUBLE_EQ(clamped.edf[3], ra::equivalent_dof(ra::Statistic::oadev, -2, rows[3].m, 1001));
  EXPECT_THROW(ra::equivalent_dof(ra::Statistic::oadev, -3, 4, 1001), resotherm::RequestError);
  EXPECT_THROW(ra::equivalent_dof(ra::Statistic::oadev, 0, 600, 1001), resotherm::DataError);
}

TEST(EquivalentDof, AnEdfAFormulaPutsAtOrBelowZeroIsNone) {
  // Thêo1's α = −2 formula (Howe and Peppler 2003) is negative for r above
  // about 0.61·N: on 600 samples at m = 512 (τ = 384 τ0) it is −0.0177.
  ASSERT_LT(ra::total_edf(ra::Statistic::theo1, -2, 512, 600), 0.0);
  ASSERT_GT(ra::total_edf(ra::Statistic::theo1, -2, 10, 600), 0.0);
  ra::DeviationResult dev;
  dev.statistic = ra::Statistic::theo1;
  dev.m = {10, 512};
  dev.tau_s = {7.5, 384};
  dev.deviation = {1.0, 2.0};
  dev.n_terms = {1, 1};
  const std::vector<int> alpha = {-2, -2};
  const auto curve = ra::confidence_intervals(dev, alpha, 600);
  EXPECT_DOUBLE_EQ(curve.edf[0], ra::total_edf(ra::Statistic::theo1, -2, 10, 600));
  EXPECT_LT(curve.ci_low[0], 1.0);
  EXPECT_GT(curve.ci_high[0], 1.0);
  EXPECT_TRUE(std::isnan(curve.edf[1]));
  EXPECT_TRUE(std::isnan(curve.ci_low[1]));
  EXPECT_TRUE(std::isnan(curve.ci_high[1]));
}

TEST(EquivalentDof, EmpiricalFormulaIsCloseForWhiteFmAtLongTau) {
  // NIST SP 1065 Table 5 vs GR for the overlapping ADEV of white FM: the
  // empirical formula is within 10 % once m ≥ 16 (N = 1001).
  for (std::size_t m : {16, 32, 64, 128, 256}) {
    const double gr = ra::equivalent_dof(ra::Statistic::oadev, 0, m, 1001);
    EXPECT_NEAR(ra::simple_edf(0, m, 1001) / gr, 1, 0.10) << m;
  }
  EXPECT_THROW(ra::simple_edf(-3, 4, 1001), resotherm::RequestError);
}

// allantools' range (its ci.edf_simple, which gradev's intervals use): the
// same numbers inside SP 1065's, Table 5 as written at m ≥ N/2, N − 1 for
// an α outside the table.
TEST(SimpleEdf, AllantoolsRangeIsTable5WithoutItsLimits) {
  constexpr auto wide = ra::EdfRange::allantools;
  for (int alpha : {2, 1, 0, -1, -2})
    for (std::size_t m : {1, 2, 7, 100, 499}) EXPECT_EQ(ra::simple_edf(alpha, m, 1000, wide), ra::simple_edf(alpha, m, 1000)) << alpha;
  EXPECT_THROW(ra::simple_edf(2, 500, 1000), resotherm::DataError);
  // SP 1065 Table 5, N = 1000 phase points, past N/2.
  const double n = 1000;
  for (double m : {500.0, 600.0, 999.0}) {
    const auto k = static_cast<std::size_t>(m);
    EXPECT_NEAR(ra::simple_edf(2, k, 1000, wide), (n + 1) * (n - 2 * m) / (2 * (n - m)), 1e-12 * n) << m;  // ≤ 0
    EXPECT_NEAR(ra::simple_edf(0, k, 1000, wide),
                (3 * (n - 1) / (2 * m) - 2 * (n - 2) / n) * (4 * m * m / (4 * m * m + 5)), 1e-12) << m;
    EXPECT_NEAR(ra::simple_edf(-1, k, 1000, wide), 5 * n * n / (4 * m * (n + 3 * m)), 1e-12) << m;
    EXPECT_NEAR(ra::simple_edf(-2, k, 1000, wide),
                (n - 2) / (m * (n - 3) * (n - 3)) * ((n - 1) * (n - 1) - 3 * m * (n - 1) + 4 * m * m), 1e-9) << m;
    EXPECT_TRUE(std::isnan(ra::simple_edf(1, k, 1000, wide))) << m;  // log((N − 1)/2m) < 0 under the root
  }
  EXPECT_LE(ra::simple_edf(2, 600, 1000, wide), 0.0);
  EXPECT_EQ(ra::simple_edf(-3, 4, 1000, wide), 999.0);
  EXPECT_EQ(ra::simple_edf(7, 4, 1000, wide), 999.0);
  EXPECT_THROW(ra::simple_edf(2, 0, 1000, wide), resotherm::DataError);
}
