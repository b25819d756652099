// resotherm calibrate: glitched samples counted in the summary and the
// model's provenance; a log with too many is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

// A simulated log (scenario, seed 5) with `count` cells of `column`, one
// every `every` data rows from row `first`, replaced by `value`.
std::string glitched_log(const std::filesystem::path& dir, std::size_t every, std::size_t count,
                         const std::string& scenario = "ramp-chamber", const std::string& column = "rate_dph",
                         const std::string& value = "1800000", std::size_t first = 0) {
  const auto clean = dir / (scenario + ".csv");
  if (!std::filesystem::exists(clean)) {
    const RunResult s = run_resotherm("simulate --scenario " + scenario + " --seed 5 --out " + q(clean));
    EXPECT_EQ(s.status, 0) << s.err;
  }
  std::istringstream in(read_file(clean));
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  std::size_t col = 0, c = 0;
  {
    std::stringstream ss(line);
    for (std::string name; std::getline(ss, name, ','); ++c)
      if (name == column) col = c;
  }
  std::size_t row = 0, planted = 0;
  while (std::getline(in, line)) {
    ++row;
    if (row > first && (row - first) % every == 0 && planted < count) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
      f[col] = value;
      line.clear();
      for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "," : "") + f[i];
      ++planted;
    }
    out += line + "\n";
  }
  return out;
}

TEST(CalibrateOutliers, CountedInSummaryAndProvenance) {
  const auto dir = scratch_dir();
  write_file(dir / "glitched.csv", glitched_log(dir, 997, 12));
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "glitched.csv") + " --out " + q(dir / "m.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Outliers left out: 12 rows (rate 12, frequency 0, temperature 0"), std::string::npos) << r.out;
  const auto m = nlohmann::json::parse(read_file(dir / "m.json"));
  EXPECT_EQ(m["provenance"]["options"]["outliers"], "rate_dph: rows 12 (rate 12, frequency 0, temperature 0)");
  EXPECT_NE(m["provenance"]["options"]["outlier_rule"].get<std::string>().find("running median of 21"), std::string::npos);
  // The clean log loses none.
  const RunResult c = run_resotherm("calibrate --input " + q(dir / "ramp-chamber.csv") + " --out " + q(dir / "c.json"));
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("Outliers left out: 0 rows"), std::string::npos) << c.out;
}

TEST(CalibrateOutliers, TooManyIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir / "bad.csv", glitched_log(dir, 20, 100000));  // 5 % of the rows
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "bad.csv") + " --out " + q(dir / "m.json"));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.err.find("hold outliers"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
  // The limit is an option.
  const RunResult ok = run_resotherm("calibrate --input " + q(dir / "bad.csv") + " --out " + q(dir / "m.json") +
                                     " --max-outliers 0.1");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// The staircase (plateau method): spikes in the rate and dropouts of the
// frequency to 0 do not move the plateaus or the model.
TEST(CalibrateOutliers, PlateauDetectionIsNotFooled) {
  const auto dir = scratch_dir();
  std::string log = glitched_log(dir, 1999, 20, "paper-chamber");
  write_file(dir / "spiky.csv", log);
  write_file(dir / "g.csv", glitched_log(dir, 3001, 5, "paper-chamber", "freq_hz", "0", 1000));
  const RunResult clean = run_resotherm("calibrate --input " + q(dir / "paper-chamber.csv") + " --out " + q(dir / "c.json"));
  const RunResult spiky = run_resotherm("calibrate --input " + q(dir / "spiky.csv") + " --out " + q(dir / "s.json"));
  const RunResult drop = run_resotherm("calibrate --input " + q(dir / "g.csv") + " --out " + q(dir / "g.json"));
  ASSERT_EQ(clean.status, 0) << clean.err;
  ASSERT_EQ(spiky.status, 0) << spiky.err;
  ASSERT_EQ(drop.status, 0) << drop.err;
  EXPECT_NE(spiky.out.find("plateau detection: 20 rows (rate 20, frequency 0"), std::string::npos) << spiky.out;
  EXPECT_NE(drop.out.find("plateau detection: 5 rows (rate 0, frequency 5"), std::string::npos) << drop.out;
  const auto mc = nlohmann::json::parse(read_file(dir / "c.json")), ms = nlohmann::json::parse(read_file(dir / "s.json")),
             mg = nlohmann::json::parse(read_file(dir / "g.json"));
  EXPECT_EQ(ms["method"], "plateaus");
  for (const auto* m : {&ms, &mg}) {
    ASSERT_EQ((*m)["bias"]["coefficients"].size(), mc["bias"]["coefficients"].size());
    for (std::size_t i = 0; i < mc["bias"]["coefficients"].size(); ++i) {
      const double a = (*m)["bias"]["coefficients"][i].get<double>(), b = mc["bias"]["coefficients"][i].get<double>();
      EXPECT_NEAR(a, b, 1e-3 * std::abs(b) + 1e-6) << i;
    }
    EXPECT_NEAR((*m)["thermometer"]["k_hz_per_c"].get<double>(), mc["thermometer"]["k_hz_per_c"].get<double>(), 1e-6);
  }
}

// The report's fit-quality table shows what the rule left out and the rule,
// as the model's provenance records them: the ramp path (counts and rule)
// and the plateau path (counts).
TEST(CalibrateOutliers, CountsAndRuleInTheReport) {
  const auto dir = scratch_dir();
  write_file(dir / "glitched.csv", glitched_log(dir, 997, 12));
  write_file(dir / "spiky.csv", glitched_log(dir, 1999, 20, "paper-chamber"));
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "glitched.csv") + " --out " + q(dir / "m.json") +
                                    " --report " + q(dir / "rep"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(dir / "rep" / "index.html");
  const std::size_t quality = html.find("Fit quality");
  ASSERT_NE(quality, std::string::npos);
  const std::size_t left_out = html.find("samples left out", quality);
  ASSERT_NE(left_out, std::string::npos) << html;
  EXPECT_NE(html.find("rate_dph: rows 12 (rate 12, frequency 0, temperature 0)", left_out), std::string::npos) << html;
  EXPECT_NE(html.find("running median of 21 samples", left_out), std::string::npos) << html;
  const RunResult p = run_resotherm("calibrate --input " + q(dir / "spiky.csv") + " --out " + q(dir / "s.json") +
                                    " --report " + q(dir / "prep"));
  ASSERT_EQ(p.status, 0) << p.err;
  const std::string phtml = read_file(dir / "prep" / "index.html");
  EXPECT_NE(phtml.find("rate_dph: rows 20 (rate 20, frequency 0, temperature 0)"), std::string::npos) << phtml;
}

}  // namespace
}  // namespace resotherm::test
