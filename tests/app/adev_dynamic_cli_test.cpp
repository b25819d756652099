// `resotherm adev --dynamic --window S`: sigma(tau, t) of sliding windows.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

// 400 s at 100 Hz of white noise whose σ doubles at t = 200 s.
std::string louder_later(const std::filesystem::path& dir) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "time_s,rate_dph\n";
  char buf[64];
  for (int i = 0; i < 40000; ++i) {
    std::snprintf(buf, sizeof buf, "%.2f,%.17g\n", i * 0.01, (i < 20000 ? 1.0 : 2.0) * g(rng));
    text += buf;
  }
  write_file(dir / "rate.csv", text);
  return (dir / "rate.csv").string();
}

TEST(AdevDynamicCli, WindowsFollowTheChangeOfNoise) {
  const auto csv = louder_later(scratch_dir());
  const auto r = run_resotherm("adev --input " + q(csv) + " --col rate_dph --dynamic --window 40 --step 20 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["window_samples"], 4000);
  EXPECT_EQ(j["step_samples"], 2000);
  ASSERT_EQ(j["t_centre_s"].size(), 19u);
  EXPECT_DOUBLE_EQ(j["t_centre_s"][0].get<double>(), 20.0);
  EXPECT_EQ(j["m"].back(), 512);
  ASSERT_EQ(j["deviation"].size(), 19u);
  EXPECT_EQ(j["deviation"][0].size(), j["tau_s"].size());
  EXPECT_NEAR(j["deviation"][0][0].get<double>(), 1.0, 0.05);
  EXPECT_NEAR(j["deviation"][18][0].get<double>(), 2.0, 0.1);
  EXPECT_EQ(j["units"]["deviation"], "dph");
  // The first window is the plain adev of the first 40 s.
  std::string head = "time_s,rate_dph\n";
  const std::string all = read_file(csv);
  std::size_t pos = all.find('\n') + 1;
  for (int i = 0; i < 4000; ++i) {
    const std::size_t end = all.find('\n', pos) + 1;
    head += all.substr(pos, end - pos);
    pos = end;
  }
  write_file(std::filesystem::path(csv).parent_path() / "head.csv", head);
  const auto one = run_resotherm("adev --input " + q(std::filesystem::path(csv).parent_path() / "head.csv") +
                                 " --col rate_dph --json");
  ASSERT_EQ(one.status, 0) << one.err;
  const auto oj = nlohmann::json::parse(one.out);
  ASSERT_EQ(oj["adev"].size(), j["deviation"][0].size());
  for (std::size_t i = 0; i < oj["adev"].size(); ++i)
    EXPECT_NEAR(oj["adev"][i].get<double>() / j["deviation"][0][i].get<double>(), 1.0, 1e-12) << i;
  const auto text = run_resotherm("adev --input " + q(csv) + " --col rate_dph --dynamic --window 100");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("t_centre_s"), std::string::npos);
  EXPECT_NE(text.out.find("every 5000 samples"), std::string::npos) << text.out;  // step: half the window
}

TEST(AdevDynamicCli, Errors) {
  const auto csv = louder_later(scratch_dir());
  const std::string base = "adev --input " + q(csv) + " --col rate_dph ";
  EXPECT_EQ(run_resotherm(base + "--dynamic").status, 2);                 // no window
  EXPECT_EQ(run_resotherm(base + "--window 10").status, 2);               // window without --dynamic
  EXPECT_EQ(run_resotherm(base + "--dynamic --window 10 --stat mtie").status, 2);
  EXPECT_EQ(run_resotherm("adev --input " + q(csv) + " --col rate_dph,time_s --rate-hz 100 --dynamic --window 10").status, 2);
  const auto too_long = run_resotherm(base + "--dynamic --window 1000");
  EXPECT_EQ(too_long.status, 1);
  EXPECT_NE(too_long.err.find("--window"), std::string::npos) << too_long.err;
}

}  // namespace
}  // namespace resotherm::test
