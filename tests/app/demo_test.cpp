// resotherm demo: the seed paper's result reproduced on the simulator, and
// its open claim measured (docs/physics.md). Every number is read from the
// summary.json the command writes; the bounds are set from the paper's result.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "support/cli.hpp"

namespace {

using namespace resotherm::test;

class Demo : public ::testing::Test {
 protected:
  // One demo run shared by the tests of this suite in this process (about
  // 2 s). ctest runs each test in its own process, in parallel: one folder
  // per process.
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::path(RESOTHERM_TEST_TMP) /
                                     ("Demo.shared-" + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    result_ = new RunResult(run_resotherm("demo --out '" + dir_->string() + "'"));
    if (result_->status == 0) summary_ = new nlohmann::json(nlohmann::json::parse(read_file(*dir_ / "summary.json")));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);  // ~70 MB of CSVs
    delete dir_;
    delete result_;
    delete summary_;
  }
  void SetUp() override {
    ASSERT_EQ(result_->status, 0) << result_->err;
    ASSERT_NE(summary_, nullptr);
  }
  static const nlohmann::json& summary() { return *summary_; }
  static std::filesystem::path* dir_;
  static RunResult* result_;
  static nlohmann::json* summary_;
};
std::filesystem::path* Demo::dir_ = nullptr;
RunResult* Demo::result_ = nullptr;
nlohmann::json* Demo::summary_ = nullptr;

TEST_F(Demo, ThermometerMatchesThePaper) {
  // Eq. (18): k = 0.0536 Hz/°C within 2 %; f0 = 3837.47 Hz within 0.1 Hz.
  EXPECT_NEAR(summary()["thermometer"]["k_hz_per_c"].get<double>(), 0.0536, 0.02 * 0.0536);
  EXPECT_NEAR(summary()["thermometer"]["f0_hz"].get<double>(), 3837.47, 0.1);
}

TEST_F(Demo, BiasModelMatchesThePaper) {
  // Eq. (19): c0, c1 within 5 %, c2 within 10 %.
  const auto c = summary()["bias"]["coefficients"].get<std::vector<double>>();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0], 1469.5, 0.05 * 1469.5);
  EXPECT_NEAR(c[1], -36.92, 0.05 * 36.92);
  EXPECT_NEAR(c[2], -0.25, 0.10 * 0.25);
}

TEST_F(Demo, CompensationReducesTheStaticDriftLikeThePaper) {
  // §3.3: about 3 °/h before, about 1 °/h after; the issue: after ≤ 1.2 °/h
  // and at least 60 % less, at τ = 10 s.
  EXPECT_EQ(summary()["tau_s"].get<double>(), 10.0);
  const double before = summary()["stability_before"].get<double>();
  const double after = summary()["stability_after"].get<double>();
  EXPECT_LE(after, 1.2);
  EXPECT_GE(1.0 - after / before, 0.60);
  EXPECT_NEAR(summary()["reduction"].get<double>(), 1.0 - after / before, 1e-12);
}

TEST_F(Demo, ResonatorIsTheBetterThermometerUnderAChangingAmbient) {
  // The open claim: with the resonator lagging the case by tens of minutes,
  // sensorless compensation leaves ≥ 3× less drift than a case sensor and
  // stays within 25 % of compensating with the true resonator temperature.
  const auto& w = summary()["thermometer_comparison"]["ambient-swing"];
  const double sensorless = w["sensorless"].get<double>();
  EXPECT_LE(3.0 * sensorless, w["case_sensor"].get<double>());
  EXPECT_LE(sensorless, 1.25 * w["ideal"].get<double>());
}

TEST_F(Demo, PrintsTheTableAndWritesTheFilesItNames) {
  for (const char* word : {"paper", "resotherm", "Hz/°C", "°/h", "sensorless", "case sensor", "ideal"})
    EXPECT_NE(result_->out.find(word), std::string::npos) << word;
  for (const auto& [key, file] : summary()["files"].items())
    EXPECT_TRUE(std::filesystem::exists(*dir_ / file.get<std::string>())) << key;
}

TEST_F(Demo, IsTheDocumentedCommandPipelineNotASpecialPath) {
  // simulate → calibrate → compensate → stability by hand, with the demo's
  // seeds (chamber: seed, static: seed + 1), gives the demo's numbers.
  auto dir = scratch_dir();
  std::string d(1, '\'');
  d += dir.string();
  d += '/';
  ASSERT_EQ(run_resotherm("simulate --scenario paper-chamber --seed 1 --out " + d + "ch.csv'").status, 0);
  const auto cal = run_resotherm("calibrate --input " + d + "ch.csv' --bias-order 2 --out " + d + "m.json'");
  ASSERT_EQ(cal.status, 0) << cal.err;
  ASSERT_EQ(run_resotherm("simulate --scenario paper-static --seed 2 --out " + d + "st.csv'").status, 0);
  ASSERT_EQ(run_resotherm("compensate --model " + d + "m.json' --input " + d + "st.csv' --out " + d + "c.csv'").status, 0);
  const auto before = run_resotherm("stability --input " + d + "c.csv' --col rate_dph --json");
  const auto after = run_resotherm("stability --input " + d + "c.csv' --col rate_comp --json");
  ASSERT_EQ(after.status, 0) << after.err;
  const auto model = nlohmann::json::parse(read_file(dir / "m.json"));
  EXPECT_DOUBLE_EQ(model["thermometer"]["k_hz_per_c"].get<double>(), summary()["thermometer"]["k_hz_per_c"].get<double>());
  EXPECT_DOUBLE_EQ(model["thermometer"]["f0_hz"].get<double>(), summary()["thermometer"]["f0_hz"].get<double>());
  // Same samples, same model: equal up to the summation order of the statistic.
  EXPECT_NEAR(nlohmann::json::parse(before.out)["stability"].get<double>(), summary()["stability_before"].get<double>(), 1e-9);
  EXPECT_NEAR(nlohmann::json::parse(after.out)["stability"].get<double>(), summary()["stability_after"].get<double>(), 1e-9);
}

// The table with this caption in a report page, from <table> to </table>.
std::string table_with_caption(const std::string& html, const std::string& caption) {
  const auto at = html.find("<caption>" + caption + "</caption>");
  if (at == std::string::npos) return "";
  const auto begin = html.rfind("<table", at);
  return html.substr(begin, html.find("</table>", at) - begin);
}

TEST_F(Demo, ReportCarriesTheSameModelSectionsAsCalibrateReport) {
  // The demo calibrates through the same library call as `calibrate`: its
  // report shows the same model table (with standard errors) and fit quality.
  auto dir = scratch_dir();
  const auto cal = run_resotherm("calibrate --input '" + (*dir_ / "chamber.csv").string() + "' --bias-order 2 --out '" +
                                 (dir / "m.json").string() + "' --report '" + (dir / "report").string() + "'");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const std::string demo = read_file(*dir_ / "index.html");
  const std::string calibrate = read_file(dir / "report" / "index.html");
  for (const char* caption : {"The model (MODEL.json)", "Fit quality"}) {
    const std::string t = table_with_caption(demo, caption);
    EXPECT_NE(t, "") << caption;
    EXPECT_EQ(t, table_with_caption(calibrate, caption)) << caption;
  }
  EXPECT_NE(table_with_caption(demo, "The model (MODEL.json)").find("std. error"), std::string::npos);
}

}  // namespace
