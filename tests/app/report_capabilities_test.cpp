// The report's verdicts against --limits, the statistics asked for with
// --stat, the noise terms labelled honestly, and the sections of models
// calibrated from ramps, die sensors and several axes (simulated logs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "report_fixture.hpp"
#include "support/cli.hpp"

using namespace resotherm::test;
namespace fs = std::filesystem;

namespace {
std::string report_args(const FixtureFiles& f, const fs::path& out) {
  return "report --model '" + f.model.string() + "' --chamber '" + f.chamber.string() + "' --run '" + f.run.string() +
         "' --out '" + out.string() + "'";
}
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
// The cells of the table row whose first cell starts with `first`.
std::string row_of(const std::string& html, const std::string& first) {
  const auto at = html.find("<tr><td>" + first);
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</tr>", at) - at);
}
}  // namespace

TEST(ReportLimits, AVerdictLinePerQuantityAtTheTopPassAndFail) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir);
  write_file(dir / "limits.json",
             "{\"bias_stability_after\": {\"max\": 100},\n \"k_hz_per_c\": {\"min\": 0.06},\n"
             " \"stability_improvement\": {\"min\": 1.5},\n \"arw_after\": {\"max\": 1000}}\n");
  const auto out = dir / "rep";
  const auto r = run_resotherm(report_args(f, out) + " --limits '" + (dir / "limits.json").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  // The fixture's k is 0.0536 Hz/°C: below the 0.06 minimum.
  EXPECT_TRUE(has(r.out, "limits: PASS bias_stability_after = ")) << r.out;
  EXPECT_TRUE(has(r.out, "limits: FAIL k_hz_per_c = 0.0536 Hz/°C, not ≥ 0.06 Hz/°C")) << r.out;
  EXPECT_TRUE(has(r.out, "limits: PASS stability_improvement = ")) << r.out;
  const std::string html = read_file(out / "index.html");
  const auto verdict = html.find("<h2>Verdict against limits</h2>");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.find("<h2>Summary</h2>")) << "the verdict is not at the top";
  EXPECT_TRUE(has(html, "<li class=\"fail\">FAIL k_hz_per_c = 0.0536 Hz/°C, not ≥ 0.06 Hz/°C</li>"));
  EXPECT_TRUE(has(html, "3 of 4 limits met, 1 failed"));
}

TEST(ReportLimits, ABadOrUnknownLimitIsOneLineNamingFileLineColumnAndWritesNothing) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir);
  const auto out = dir / "rep";
  write_file(dir / "bad.json", "{\"bias_stability_after\": {\"max\": 2},\n \"bias_stabilty_after\": {\"max\": 2}}\n");
  auto r = run_resotherm(report_args(f, out) + " --limits '" + (dir / "bad.json").string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.err, (dir / "bad.json").string() + ":2:2: unknown quantity 'bias_stabilty_after' (known: k_hz_per_c,"))
      << r.err;
  EXPECT_FALSE(fs::exists(out / "index.html"));
  write_file(dir / "broken.json", "{\"k_hz_per_c\": {\"min\": 0.05,}}");
  r = run_resotherm(report_args(f, out) + " --limits '" + (dir / "broken.json").string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.err, (dir / "broken.json").string() + ":1:")) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReportStatistics, SeveralStatisticsOnOnePlotAndAnUnknownOneIsAUsageError) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 4000);
  const auto out = dir / "rep";
  auto r = run_resotherm(report_args(f, out) + " --stat oadev,mdev");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = read_file(out / "adev.svg");
  for (const char* key : {"before, oadev", "after, oadev", "before, mdev", "after, mdev"})
    EXPECT_TRUE(has(svg, std::string("<title>") + key + "</title>")) << key;
  EXPECT_TRUE(has(svg, "Stability: oadev, mdev"));
  r = run_resotherm(report_args(f, dir / "rep2") + " --stat oadev,nodev");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(has(r.err, "unknown statistic 'nodev' (known: oadev, adev, mdev")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "rep2"));
}

// The demo's uncompensated run rises with τ because of the thermal drift
// (the paper's ~627 °/h raw rate follows the temperature): that rise is not
// rate random walk, and the table says so; after compensation it is gone.
TEST(ReportNoise, ThermalDriftBeforeCompensationIsNotReportedAsRateRandomWalk) {
  const auto dir = scratch_dir();
  const auto r = run_resotherm("demo --out '" + (dir / "demo").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(dir / "demo" / "index.html");
  const std::string k = row_of(html, "K, rate random walk");
  ASSERT_FALSE(k.empty()) << "no K row in the noise table";
  EXPECT_TRUE(has(k, "<td>drift-dominated</td>")) << k;
  const std::string n = row_of(html, "N, angle random walk");
  ASSERT_FALSE(n.empty());
  EXPECT_FALSE(has(n, "drift-dominated")) << "white noise is there before compensation too: " << n;
}

namespace {
// simulate SCENARIO → calibrate (extra options) → report --chamber; returns the report folder.
fs::path simulated_report(const fs::path& dir, const std::string& scenario, const std::string& calibrate_options) {
  const fs::path log = dir / (scenario + ".csv"), model = dir / (scenario + ".model.json"), out = dir / scenario;
  auto r = run_resotherm("simulate --scenario " + scenario + " --seed 3 --out '" + log.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  r = run_resotherm("calibrate --input '" + log.string() + "' --out '" + model.string() + "' " + calibrate_options);
  EXPECT_EQ(r.status, 0) << r.err;
  r = run_resotherm("report --model '" + model.string() + "' --chamber '" + log.string() + "' --out '" + out.string() +
                    "' --title '" + scenario + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  return out;
}
}  // namespace

TEST(ReportCalibrations, ARampShowsHeatingAndCoolingApartTheLagTheDtTermAndThePredictionBand) {
  const auto out = simulated_report(scratch_dir(), "ramp-chamber", "--method ramp");
  const std::string html = read_file(out / "index.html");
  EXPECT_TRUE(has(html, "τ1, identified thermal lag"));
  EXPECT_TRUE(has(html, "d, dT/dt term"));
  const std::string svg = read_file(out / "bias.svg");
  EXPECT_TRUE(has(svg, "<title>heating (τ-averaged)</title>"));
  EXPECT_TRUE(has(svg, "<title>cooling (τ-averaged)</title>"));
  EXPECT_TRUE(has(svg, "<title>q ± 1σ prediction</title>"));
}

TEST(ReportCalibrations, ADieSensorModelWithItsChamberLogShowsTheBiasAgainstTheSensor) {
  const auto out = simulated_report(scratch_dir(), "mems-die-sensor", "--sensor-col die_temp_c --rate-col rate_dps");
  ASSERT_TRUE(fs::exists(out / "index.html"));
  EXPECT_FALSE(fs::exists(out / "thermometer.svg")) << "a sensor model has no frequency thermometer to draw";
  EXPECT_TRUE(has(read_file(out / "bias.svg"), "Sensor temperature T"));
}

TEST(ReportCalibrations, ThreeAxesGiveASectionPerAxisAndASummaryTableAcrossThem) {
  const auto out = simulated_report(scratch_dir(), "three-axis",
                                    "--rate-col rate_x_dph,rate_y_dph,rate_z_dph --freq-col freq_x_hz,freq_y_hz,freq_z_hz");
  const std::string html = read_file(out / "index.html");
  EXPECT_TRUE(has(html, "<h2>Axes</h2>"));
  EXPECT_TRUE(has(html, "<caption>3 axes</caption>"));
  for (const char* a : {"x", "y", "z"})
    EXPECT_TRUE(has(html, std::string("<h2>Calibration, axis rate_") + a + "_dph</h2>")) << a;
  EXPECT_TRUE(fs::exists(out / "bias_rate_y_dph.svg"));
  EXPECT_TRUE(fs::exists(out / "thermometer_rate_z_dph.svg"));
}

TEST(ReportCalibrations, ARateTableModelShowsTheScaleFactorAgainstTemperatureWithItsBand) {
  const auto out = simulated_report(scratch_dir(), "rate-table", "--ref-rate-col ref_rate_dph");
  const std::string html = read_file(out / "index.html");
  EXPECT_TRUE(has(html, "s1 (scale factor, T̂^1)"));
  ASSERT_TRUE(fs::exists(out / "scale_factor.svg"));
  const std::string svg = read_file(out / "scale_factor.svg");
  EXPECT_TRUE(has(svg, "<title>SF − 1</title>"));
  EXPECT_TRUE(has(svg, "<title>±1σ</title>"));
  EXPECT_TRUE(has(svg, "SF − 1 (ppm)"));
}

// A ramp's thermometer is drawn against the lagged chamber temperature it
// was fitted to: the log then lies on the line (residual SD near the fit's),
// where against the raw chamber reading it is a hysteresis loop.
TEST(ReportCalibrations, ARampThermometerIsDrawnAgainstTheLaggedChamberTemperature) {
  const auto out = simulated_report(scratch_dir(), "ramp-chamber", "--method ramp");
  const std::string svg = read_file(out / "thermometer.svg");
  EXPECT_TRUE(has(svg, "Chamber temperature through the lags, T"));
  // Column 3 of the log: the residual from k·T + f0, mHz.
  std::ifstream in(out / "thermometer_log.dat");
  std::string line;
  double sum2 = 0;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double t, f, r;
    row >> t >> f >> r;
    sum2 += r * r, ++n;
  }
  ASSERT_GT(n, 100u);
  const double rms_mhz = std::sqrt(sum2 / n);
  std::printf("[ ramp     ] thermometer residual rms against the lagged chamber: %.3g mHz over %zu points\n", rms_mhz, n);
  EXPECT_LT(rms_mhz, 5.0) << "the log does not lie on the fitted line";
}
