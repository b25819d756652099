// Hostile records and names that are valid: a record of period 2, the
// longest file names, three columns that are not a hat's.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

// σ = 0 at every even m (each average of two samples is the same): adev
// died in the noise-parameter reading with an internal message.
TEST(HostileRecords, AdevOfARecordOfPeriodTwo) {
  const auto dir = scratch_dir();
  std::string csv = "time_s,rate_dph\n";
  for (int i = 0; i < 2000; ++i) csv += std::to_string(i) + (i % 2 ? ",1\n" : ",-1\n");
  write_file(dir / "p2.csv", csv);
  for (const char* out : {"", " --json"}) {
    const auto r = run_resotherm("adev --input " + q(dir / "p2.csv") + " --col rate_dph" + out);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("read_noise_parameters"), std::string::npos) << r.err;
  }
  const auto j = nlohmann::json::parse(run_resotherm("adev --input " + q(dir / "p2.csv") + " --col rate_dph --json").out);
  EXPECT_EQ(j["adev"][1], 0.0);  // m = 2
}

// Every third angle missing: no two consecutive rates, but every gradev
// term x[i], x[i+m], x[i+2m] with m a multiple of 3 (and many others) is
// there; the noise type comes from the angles 3 apart. It was refused.
TEST(HostileRecords, GradevOfAnglesWithEveryThirdMissing) {
  const auto dir = scratch_dir();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string csv = "time_s,angle_deg\n";
  double angle = 0;
  for (int i = 0; i < 3000; ++i) {
    angle += 0.01 * g(rng);  // white rate
    csv += std::to_string(i) + "," + (i % 3 == 2 ? std::string() : std::to_string(angle)) + "\n";
  }
  write_file(dir / "a.csv", csv);
  const auto r = run_resotherm("adev --input " + q(dir / "a.csv") +
                               " --col angle_deg --kind angle --missing skip --stat gradev --taus 3,6,30 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["m"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(j["n_terms"][i].get<int>(), 600) << i;
    EXPECT_GT(j["adev"][i].get<double>(), 0.0) << i;
    EXPECT_EQ(j["alpha"][i], 0) << i;  // white rate noise: white FM
  }
  EXPECT_EQ(j["missing"]["noise_id_stride"], 3);
  const auto text = run_resotherm("adev --input " + q(dir / "a.csv") +
                                  " --col angle_deg --kind angle --missing skip --stat gradev --taus 3,6,30");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("every 3 (no two consecutive rates present)"), std::string::npos) << text.out;
}

// A valid file name of up to 255 bytes: the temporary name beside it was
// 22 bytes longer, and the write failed with "File name too long".
TEST(HostileFiles, TheLongestValidFileNamesAreWritten) {
  const auto dir = scratch_dir();
  for (const std::size_t length : {234, 250, 255}) {
    const auto out = dir / (std::string(length - 4, 'x') + ".csv");
    const auto r = run_resotherm("simulate --scenario paper-static --duration 60 --out " + q(out));
    EXPECT_EQ(r.status, 0) << length << ": " << r.err;
    EXPECT_TRUE(std::filesystem::exists(out)) << length;
  }
}

// ab + bc + ca = 0 for pairwise differences: one column three times (or a
// sign flipped) is not a hat's input and was analysed as one.
TEST(HostileRecords, HatRefusesColumnsThatDoNotClose) {
  const auto dir = scratch_dir();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "time_s,x,y,z,flip\n";
  for (int i = 0; i < 5000; ++i) {
    const double a = g(rng), b = g(rng), c = g(rng);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%d,%.17g,%.17g,%.17g,%.17g\n", i, a - b, b - c, c - a, a - c);
    text += buf;
  }
  write_file(dir / "hat.csv", text);
  // The same values under three names.
  std::string copied = "time_s,p,q,r\n";
  for (int i = 0; i < 5000; ++i) {
    const std::string v = std::to_string(g(rng));
    copied += std::to_string(i) + "," + v + "," + v + "," + v + "\n";
  }
  write_file(dir / "same.csv", copied);
  const auto good = run_resotherm("hat --input " + q(dir / "hat.csv") + " --cols x,y,z");
  EXPECT_EQ(good.status, 0) << good.err;
  for (const auto& [file, cols] : {std::pair{"same.csv", "p,q,r"}, std::pair{"hat.csv", "x,y,flip"}}) {
    const auto r = run_resotherm("hat --input " + q(dir / file) + " --cols " + cols);
    EXPECT_EQ(r.status, 1) << cols;
    EXPECT_NE(r.err.find("do not close"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
}

}  // namespace
}  // namespace resotherm::test
