// `resotherm adev --col a,b,c`: several columns of one file in one run,
// each exactly what the one-column run gives.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

std::string three_columns(const std::filesystem::path& dir) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "time_s,gx_dps,gy_dps,gz_dps\n";
  char buf[128];
  double walk = 0;
  for (int i = 0; i < 4000; ++i) {
    walk += 0.01 * g(rng);
    std::snprintf(buf, sizeof buf, "%.2f,%.17g,%.17g,%.17g\n", i * 0.01, g(rng), 2 * g(rng) + walk, 0.5 * g(rng));
    text += buf;
  }
  const auto path = dir / "gyro.csv";
  write_file(path, text);
  return path.string();
}

TEST(AdevColumnsCli, JsonArrayOfTheOneColumnDocuments) {
  const auto csv = three_columns(scratch_dir());
  const auto r = run_resotherm("adev --input " + q(csv) + " --col gx_dps,gy_dps,gz_dps --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto all = nlohmann::json::parse(r.out);
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), 3u);
  const char* cols[] = {"gx_dps", "gy_dps", "gz_dps"};
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(cols[k]);
    const auto one = run_resotherm("adev --input " + q(csv) + " --col " + cols[k] + " --json");
    ASSERT_EQ(one.status, 0) << one.err;
    const auto j = nlohmann::json::parse(one.out);
    EXPECT_TRUE(j.is_object());  // one column: the document itself, as before
    EXPECT_EQ(all[k]["column"], cols[k]);
    EXPECT_EQ(all[k]["adev"], j["adev"]);
    EXPECT_EQ(all[k]["tau_s"], j["tau_s"]);
    EXPECT_EQ(all[k]["ci_low"], j["ci_low"]);
    EXPECT_EQ(all[k]["noise_parameters"], j["noise_parameters"]);
  }
  // The axes differ (so the array is not one column thrice).
  EXPECT_NE(all[0]["adev"], all[1]["adev"]);
}

TEST(AdevColumnsCli, TablesOneAfterAnotherAndErrors) {
  const auto csv = three_columns(scratch_dir());
  const auto r = run_resotherm("adev --input " + q(csv) + " --col gx_dps,gz_dps --taus decade");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("rate column 'gx_dps'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rate column 'gz_dps'"), std::string::npos) << r.out;
  EXPECT_LT(r.out.find("'gx_dps'"), r.out.find("'gz_dps'"));
  // Stdin, read once for both columns.
  const auto piped = run_resotherm("adev --input - --col gx_dps,gz_dps --taus decade --json", read_file(csv));
  ASSERT_EQ(piped.status, 0) << piped.err;
  const auto file = run_resotherm("adev --input " + q(csv) + " --col gx_dps,gz_dps --taus decade --json");
  const auto pj = nlohmann::json::parse(piped.out), fj = nlohmann::json::parse(file.out);
  ASSERT_EQ(pj.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(pj[k]["adev"], fj[k]["adev"]);
  EXPECT_EQ(run_resotherm("adev --input " + q(csv) + " --col gx_dps,gx_dps").status, 2);
  EXPECT_EQ(run_resotherm("adev --input " + q(csv) + " --col gx_dps,,gz_dps").status, 2);
  const auto missing = run_resotherm("adev --input " + q(csv) + " --col gx_dps,nope");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("nope"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace resotherm::test
