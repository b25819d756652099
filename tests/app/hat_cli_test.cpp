// `resotherm hat` end to end: three simulated units of known white-FM levels,
// their pairwise differences in one CSV, each unit's deviation back.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

TEST(HatCli, RecoversEachUnitsLevelFromThePairwiseColumns) {
  const auto dir = scratch_dir();
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  const double sigma[3] = {0.5, 0.6, 1.0};  // dph, white
  std::string text = "time_s,g1_g2,g2_g3,g3_g1\n";
  for (int i = 0; i < 100000; ++i) {
    const double a = 1.0 + sigma[0] * g(rng), b = sigma[1] * g(rng), c = -2.0 + sigma[2] * g(rng);
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.2f,%.17g,%.17g,%.17g\n", 0.01 * i, a - b, b - c, c - a);
    text += buf;
  }
  write_file(dir / "hat.csv", text);
  const auto r = run_resotherm("hat --input " + (dir / "hat.csv").string() +
                               " --cols g1_g2,g2_g3,g3_g1 --unit dph --taus 0.01,0.1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["m"].size(), 2u);
  EXPECT_EQ(j["m"][1], 10);
  const char* u[3] = {"a", "b", "c"};
  for (int k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 2; ++i) {
      const double truth = sigma[k] / std::sqrt(i == 0 ? 1.0 : 10.0);
      // ~3.5 sd of the hat's scatter (each pair's variance to ~1.7 % at m = 10,
      // 0.5 % at m = 1, the differences amplifying it for the quietest unit)
      const double tol = i == 0 ? 0.03 : 0.12;
      EXPECT_NEAR(j["units_deviation"][u[k]][i].get<double>(), truth, tol * truth) << u[k] << " " << i;
    }
  EXPECT_EQ(j["units"]["deviation"], "dph");
  const auto t = run_resotherm("hat --input " + (dir / "hat.csv").string() + " --cols g1_g2,g2_g3,g3_g1");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("sigma_a"), std::string::npos) << t.out;

  EXPECT_EQ(run_resotherm("hat --input " + (dir / "hat.csv").string() + " --cols g1_g2,g2_g3").status, 2);
  const auto empty = run_resotherm("hat --input " + (dir / "hat.csv").string() + " --cols g1_g2,,g3_g1");
  EXPECT_EQ(empty.status, 2);
  EXPECT_NE(empty.err.find("--cols: an empty column name"), std::string::npos) << empty.err;
  EXPECT_EQ(run_resotherm("hat --input " + (dir / "hat.csv").string() + " --cols g1_g2,g2_g3,nope").status, 1);
  EXPECT_EQ(run_resotherm("hat --input " + (dir / "hat.csv").string() + " --cols g1_g2,g2_g3,g3_g1 --stat mtie").status, 2);
  for (const auto& [cols, why] : {std::pair{"g1_g2,g1_g2,g3_g1", "column 'g1_g2' is asked for twice"},
                                   std::pair{"g1_g2,g2_g3,time_s", "column 'time_s' is the time column, not a rate"}}) {
    const auto r2 = run_resotherm("hat --input " + (dir / "hat.csv").string() + " --cols " + cols);
    EXPECT_EQ(r2.status, 2) << cols;
    EXPECT_NE(r2.err.find(why), std::string::npos) << r2.err;
  }
  // stdin is read once for the three columns (it was read three times: the
  // second found it empty).
  const auto piped = run_resotherm("hat --input - --cols g1_g2,g2_g3,g3_g1", read_file(dir / "hat.csv"));
  ASSERT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.out.substr(piped.out.find('\n')), t.out.substr(t.out.find('\n')));  // the first line names the input
}

// A column whose name holds a comma is named as the CSV header quotes it.
TEST(HatCli, ANameWithACommaIsQuotedAsInTheHeader) {
  const auto dir = scratch_dir();
  std::string text = "time_s,\"g1,g2\",g2_g3,\"g3 \"\"c\"\",g1\"\n";
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {  // pairwise differences of three units (they close: ab + bc + ca = 0)
    const double a = g(rng), b = g(rng), c = g(rng);
    text += std::to_string(0.01 * i) + "," + std::to_string(a - b) + "," + std::to_string(b - c) + "," +
            std::to_string(c - a) + "\n";
  }
  write_file(dir / "q.csv", text);
  const std::string input = "hat --input " + (dir / "q.csv").string() + " --taus 0.01 --cols ";
  const auto r = run_resotherm(input + "'\"g1,g2\",g2_g3,\"g3 \"\"c\"\",g1\"'");
  EXPECT_EQ(r.status, 0) << r.err;
  // As in the file, blanks may follow a closing quote.
  const auto blanks = run_resotherm(input + "'\"g1,g2\"  ,g2_g3,\"g3 \"\"c\"\",g1\" '");
  EXPECT_EQ(blanks.status, 0) << blanks.err;
  EXPECT_EQ(blanks.out, r.out);
  const auto open = run_resotherm(input + "'\"g1,g2,g2_g3,g3_g1'");
  EXPECT_EQ(open.status, 2);
  EXPECT_NE(open.err.find("--cols: a quoted name without its closing quote"), std::string::npos) << open.err;
  const auto after = run_resotherm(input + "'\"g1,g2\"x,g2_g3,g3_g1'");
  EXPECT_EQ(after.status, 2);
  EXPECT_NE(after.err.find("--cols: text after a closing quote"), std::string::npos) << after.err;
}

}  // namespace
}  // namespace resotherm::test
