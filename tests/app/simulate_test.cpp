// resotherm simulate: the command-line contract (docs/cli-contract.md).
#include <gtest/gtest.h>

#include "support/cli.hpp"

namespace {

using namespace resotherm::test;

TEST(Simulate, SameSeedGivesTheSameBytes) {
  auto dir = scratch_dir();
  const std::string a = (dir / "a.csv").string(), b = (dir / "b.csv").string(), c = (dir / "c.csv").string();
  ASSERT_EQ(run_resotherm("simulate --scenario paper-static --duration 300 --seed 7 --out " + a).status, 0);
  ASSERT_EQ(run_resotherm("simulate --scenario paper-static --duration 300 --seed 7 --out " + b).status, 0);
  ASSERT_EQ(run_resotherm("simulate --scenario paper-static --duration 300 --seed 8 --out " + c).status, 0);
  const std::string ta = read_file(a);
  EXPECT_EQ(ta, read_file(b));
  EXPECT_NE(ta, read_file(c));
  EXPECT_EQ(ta.substr(0, ta.find('\n')),
            "time_s,chamber_temp_c,case_temp_c,freq_hz,rate_dph,"
            "resonator_temp_c,true_case_temp_c,true_freq_hz,true_bias_dph,true_rate_dph");
  EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 1 + 3001);  // header + 300 s at 10 Hz, both ends
}

TEST(Simulate, ListShowsEveryScenarioWithUnits) {
  const auto r = run_resotherm("simulate --list");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"paper-chamber", "paper-static", "ambient-swing", "power-on"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  EXPECT_NE(r.out.find("resonator_tau_s"), std::string::npos);
  EXPECT_NE(r.out.find("Hz/degC"), std::string::npos);
}

TEST(Simulate, UnknownScenarioIsBadUsage) {
  auto dir = scratch_dir();
  const auto r = run_resotherm("simulate --scenario nope --out " + (dir / "x.csv").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nope"), std::string::npos);
}

TEST(Simulate, ProfileFromCsvDrivesTheChamber) {
  auto dir = scratch_dir();
  write_file(dir / "profile.csv", "time_s,temp_c\n0,20\n60,25\n120,25\n");
  const std::string out = (dir / "out.csv").string();
  const auto r = run_resotherm("simulate --scenario paper-static --profile " + (dir / "profile.csv").string() +
                               " --rate-hz 1 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = read_file(out);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 121);
  EXPECT_NE(text.find("\n30,22.5,"), std::string::npos);  // linear between rows
  EXPECT_NE(text.find("\n120,25,"), std::string::npos);
}

TEST(Simulate, BadProfileNamesFileLineColumnAndLeavesOutUntouched) {
  auto dir = scratch_dir();
  write_file(dir / "profile.csv", "time_s,temp_c\n0,20\n60,warm\n");
  write_file(dir / "out.csv", "precious\n");
  const auto r = run_resotherm("simulate --scenario paper-static --profile " + (dir / "profile.csv").string() +
                               " --out " + (dir / "out.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("profile.csv:3:4"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "out.csv"), "precious\n");
  // A temperature no chamber reaches made the simulated cells -nan and -inf.
  write_file(dir / "profile.csv", "time_s,temp_c\n0,20\n100,1e300\n");
  const auto hot = run_resotherm("simulate --scenario paper-static --profile " + (dir / "profile.csv").string() +
                                 " --out " + (dir / "out.csv").string());
  EXPECT_EQ(hot.status, 1);
  EXPECT_NE(hot.err.find("profile.csv:3:5: column 'temp_c': 1e+300 °C is not a chamber temperature"), std::string::npos)
      << hot.err;
  EXPECT_EQ(read_file(dir / "out.csv"), "precious\n");
}

}  // namespace
