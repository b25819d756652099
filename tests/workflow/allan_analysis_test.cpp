// workflow::analyse_allan: a white-noise record's Allan deviation, noise
// type and ARW in one call (IEEE Std 952: N = σ(1 s) on the −½ slope).
#include "resotherm/workflow/allan_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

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
  EXPECT_EQ(a.record.unit, "dph");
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

}  // namespace
