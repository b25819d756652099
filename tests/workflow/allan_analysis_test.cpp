// workflow::analyse_allan: a white-noise record's Allan deviation, noise
// type and ARW in one call (IEEE Std 952: N = σ(1 s) on the −½ slope).
#include "resotherm/workflow/allan_analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "analysis/support/power_law_noise.hpp"
#include "resotherm/io/number_text.hpp"
#include "support/cli.hpp"

namespace {

using namespace resotherm;

TEST(AllanAnalysis, WhiteNoiseGivesAlphaZeroAndItsAngleRandomWalk) {
  const auto dir = test::scratch_dir();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> white(0.0, 3.0);  // σ = 3 °/h at τ0 = 1 s: N = 3 °/h·√s
  std::string text = "rate_dph\n";
  for (int i = 0; i < 20000; ++i) {
    io::append_number(text, white(rng));
    text += '\n';
  }
  test::write_file(dir / "white.csv", text);
  workflow::AllanRequest request;
  request.source.input = (dir / "white.csv").string();
  request.source.rate_hz = 1.0;
  const workflow::AllanAnalysis a = workflow::analyse_allan(request);
  EXPECT_EQ(a.n_samples, 20000u);
  EXPECT_EQ(a.record.unit, (model::RateUnitLabel{core::RateUnit::deg_per_h, {}}));
  ASSERT_FALSE(a.deviation.tau_s.empty());
  EXPECT_EQ(a.deviation.tau_s[0], 1.0);
  EXPECT_NEAR(a.deviation.deviation[0], 3.0, 3.0 * 0.03);  // edf ≈ 1e4: ~1 % SD
  EXPECT_EQ(a.uncertainty.noise[0].alpha, 0);
  ASSERT_TRUE(a.uncertainty.params && a.uncertainty.params->angle_random_walk_u_rts.found);
  EXPECT_NEAR(a.uncertainty.params->angle_random_walk_u_rts.value, 3.0, 0.15);
  EXPECT_NE(workflow::allan_json(a).find("\"noise_parameters\""), std::string::npos);
  EXPECT_NE(workflow::allan_text(a).find("angle_random_walk"), std::string::npos);
}

TEST(AllanAnalysis, RefusesAnUnknownSampleIntervalAsARequestError) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "r.csv", "rate_dph\n1\n2\n3\n");
  workflow::AllanRequest request;
  request.source.input = (dir / "r.csv").string();
  EXPECT_THROW(workflow::analyse_allan(request), workflow::RequestError);
}

std::filesystem::path write_record(const std::filesystem::path& dir, const std::vector<double>& y) {
  std::string text = "rate_dph\n";
  for (double v : y) {
    io::append_number(text, v);
    text += '\n';
  }
  test::write_file(dir / "r.csv", text);
  return dir / "r.csv";
}

TEST(AllanAnalysis, ATausNoiseTypeAndIntervalDoNotDependOnTheOtherTausAsked) {
  // Flicker plus white noise: ACF, B1/R(n) and the too-few-points fallback
  // all occur. Every τ of the octave grid, and of a short list, must get the
  // same α, edf and interval as in `--taus all` (1000 τ, far above 64).
  const auto dir = test::scratch_dir();
  std::mt19937_64 rng(11);
  auto y = test::kasdin_noise(4000, -1.0, 1.0, rng);
  test::add_to(y, test::white_noise(4000, 0.5, rng));
  workflow::AllanRequest request;
  request.source.input = write_record(dir, y).string();
  request.source.rate_hz = 1.0;
  request.taus = "all";
  const workflow::AllanAnalysis all = workflow::analyse_allan(request);
  ASSERT_GT(all.deviation.m.size(), 64u);
  for (const char* taus : {"octave", "3,96,600,999"}) {
    request.taus = taus;
    const workflow::AllanAnalysis some = workflow::analyse_allan(request);
    for (std::size_t i = 0; i < some.deviation.m.size(); ++i) {
      const std::size_t m = some.deviation.m[i];
      const auto j = static_cast<std::size_t>(
          std::find(all.deviation.m.begin(), all.deviation.m.end(), m) - all.deviation.m.begin());
      ASSERT_LT(j, all.deviation.m.size()) << "m = " << m;
      EXPECT_EQ(some.uncertainty.noise[i].alpha, all.uncertainty.noise[j].alpha) << taus << ", m = " << m;
      EXPECT_EQ(some.uncertainty.noise[i].method, all.uncertainty.noise[j].method) << taus << ", m = " << m;
      EXPECT_EQ(some.uncertainty.ci.edf[i], all.uncertainty.ci.edf[j]) << taus << ", m = " << m;
      // The interval relative to σ (σ itself differs in the last bits: --taus all sums by FFT).
      EXPECT_NEAR(some.uncertainty.ci.ci_low[i] / some.deviation.deviation[i],
                  all.uncertainty.ci.ci_low[j] / all.deviation.deviation[j], 1e-12)
          << taus << ", m = " << m;
    }
  }
}

// Equal within tol, or both NaN (edf and bounds of statistics without an edf).
void expect_same(double a, double b, double tol, const std::string& where) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a) && std::isnan(b)) << where << ": " << a << " vs " << b;
    return;
  }
  EXPECT_NEAR(a, b, tol) << where;
}

class AllanIndependence : public ::testing::TestWithParam<analysis::Statistic> {};

TEST_P(AllanIndependence, ATausNoiseTypeEdfAndIntervalDoNotDependOnTheOtherTausAsked) {
  // Every statistic, from rates and from angles: as the test above, on a
  // shorter record (some --taus all cost O(N·m) per τ), still far above
  // the 64 τ from which noise identification once went octave-only.
  const analysis::Statistic stat = GetParam();
  const auto dir = test::scratch_dir();
  std::mt19937_64 rng(13);
  auto y = test::kasdin_noise(1000, -1.0, 1.0, rng);
  test::add_to(y, test::white_noise(1000, 0.5, rng));
  std::vector<double> angle{0.0};  // the same record as its angle (τ0 = 1 s)
  for (double v : y) angle.push_back(angle.back() + v);
  for (const workflow::InputKind kind : {workflow::InputKind::rate, workflow::InputKind::angle}) {
    SCOPED_TRACE(kind == workflow::InputKind::rate ? "rate input" : "angle input");
    workflow::AllanRequest request;
    request.source.input = write_record(dir, kind == workflow::InputKind::rate ? y : angle).string();
    request.source.rate_hz = 1.0;
    request.kind = kind;
    request.stat = stat;
    request.taus = "all";
    const workflow::AllanAnalysis all = workflow::analyse_allan(request);
    ASSERT_GT(all.deviation.m.size(), 64u);
    // theo1's τ is 0.75·m·τ0 (m = 10, 96, 250).
    for (const char* taus : {"octave", "decade", stat == analysis::Statistic::theo1 ? "7.5,72,187.5" : "3,96,250"}) {
      request.taus = taus;
      const workflow::AllanAnalysis some = workflow::analyse_allan(request);
      ASSERT_FALSE(some.deviation.m.empty());
      for (std::size_t i = 0; i < some.deviation.m.size(); ++i) {
        const std::size_t m = some.deviation.m[i];
        const std::string where = std::string(taus) + ", m = " + std::to_string(m);
        const auto j = static_cast<std::size_t>(
            std::find(all.deviation.m.begin(), all.deviation.m.end(), m) - all.deviation.m.begin());
        ASSERT_LT(j, all.deviation.m.size()) << where;
        EXPECT_EQ(some.uncertainty.noise[i].alpha, all.uncertainty.noise[j].alpha) << where;
        EXPECT_EQ(some.uncertainty.noise[i].method, all.uncertainty.noise[j].method) << where;
        expect_same(some.uncertainty.ci.edf[i], all.uncertainty.ci.edf[j], 0.0, where + " edf");
        // The interval relative to σ (σ's last bits depend on how the sums were split).
        expect_same(some.uncertainty.ci.ci_low[i] / some.deviation.deviation[i],
                    all.uncertainty.ci.ci_low[j] / all.deviation.deviation[j], 1e-12, where + " ci_low");
        expect_same(some.uncertainty.ci.ci_high[i] / some.deviation.deviation[i],
                    all.uncertainty.ci.ci_high[j] / all.deviation.deviation[j], 1e-12, where + " ci_high");
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryStatistic, AllanIndependence,
                         ::testing::Values(analysis::Statistic::adev, analysis::Statistic::oadev,
                                           analysis::Statistic::mdev, analysis::Statistic::tdev,
                                           analysis::Statistic::mtie, analysis::Statistic::tierms,
                                           analysis::Statistic::hdev, analysis::Statistic::ohdev,
                                           analysis::Statistic::totdev, analysis::Statistic::mtotdev,
                                           analysis::Statistic::ttotdev, analysis::Statistic::htotdev,
                                           analysis::Statistic::theo1, analysis::Statistic::pdev,
                                           analysis::Statistic::gradev),
                         [](const auto& info) { return std::string(analysis::name(info.param)); });

}  // namespace
