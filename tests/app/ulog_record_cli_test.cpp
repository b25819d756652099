// Every command that reads a ULog topic (calibrate, compensate, stability,
// adev, hat, fit, noise, report) reads it into memory: no temporary file is
// created (TMPDIR pointing nowhere changes nothing), and bad data is named
// by log, topic, row and field without any rewriting of messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <vector>

#include "resotherm/io/ulog_writer.hpp"
#include "support/cli.hpp"

namespace {

using namespace resotherm::test;
namespace fs = std::filesystem;
using resotherm::io::UlogType;

// A die-sensor warm-up as sensor_gyro: 400 rows at 10 Hz, the temperature
// rising 20 → 40 °C, x = 0.01 + 0.001·T rad/s; `bad_row` (0-based), when
// given, holds `bad_x` in x.
std::string warmup_ulog(std::size_t bad_row = static_cast<std::size_t>(-1), double bad_x = 0.0,
                        bool repeat_time = false) {
  resotherm::io::UlogWriter w;
  const auto id = w.add_topic("sensor_gyro", {{UlogType::uint64, "timestamp"},
                                              {UlogType::uint32, "device_id"},
                                              {UlogType::float32, "x"},
                                              {UlogType::float32, "temperature"}});
  for (std::size_t i = 0; i < 400; ++i) {
    const double temp_c = 20.0 + 20.0 * static_cast<double>(i) / 399.0;
    double x = 0.01 + 0.001 * temp_c + 1e-4 * std::sin(0.37 * static_cast<double>(i));
    if (i == bad_row) x = bad_x;
    const double t_us = 1e6 + 1e5 * static_cast<double>(repeat_time && i == bad_row ? i - 1 : i);
    const std::vector<double> row{t_us, 2424842.0, x, temp_c};
    w.data(id, row);
  }
  return w.bytes();
}

const std::string calibrate_args = " --topic sensor_gyro --sensor-col temperature --rate-col x --bias-order 1 --out ";

void expect_one_line_error(const RunResult& r, const std::string& what) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.find("resotherm-ulog"), std::string::npos) << r.err;
}

TEST(UlogRecordCli, CalibrateAndCompensateNeedNoTemporaryFile) {
  const fs::path dir = scratch_dir();
  write_file(dir / "w.ulg", warmup_ulog());
  // Any temporary file would have to go under TMPDIR: a folder that does not exist.
  setenv("TMPDIR", (dir / "no-such-folder").c_str(), 1);
  const auto c = run_resotherm("calibrate --input " + q(dir / "w.ulg") + calibrate_args + q(dir / "m.json"));
  const auto k = run_resotherm("compensate --model " + q(dir / "m.json") + " --input " + q(dir / "w.ulg") +
                               " --topic sensor_gyro --rate-col x --out " + q(dir / "comp.csv"));
  unsetenv("TMPDIR");
  ASSERT_EQ(c.status, 0) << c.err;
  ASSERT_EQ(k.status, 0) << k.err;
  EXPECT_FALSE(fs::exists(dir / "no-such-folder"));
  const std::string model = read_file(dir / "m.json");
  EXPECT_NE(model.find("\"ulog_device_id\": \"2424842\""), std::string::npos) << model;
  const std::string comp = read_file(dir / "comp.csv");
  EXPECT_EQ(comp.substr(0, comp.find('\n')), "timestamp,device_id,x,temperature,rate_comp");
  EXPECT_EQ(std::count(comp.begin(), comp.end(), '\n'), 401);
  // The topic's cells as `convert` writes them: integers in full, floats shortest.
  EXPECT_EQ(comp.substr(comp.find('\n') + 1, 16), "1000000,2424842,");
}

// Three pairwise differences a − b, b − c, c − a of units of 1, 2 and 0.5
// noise, 2000 rows at 100 Hz, as topic `pairs`.
std::string pairs_ulog() {
  resotherm::io::UlogWriter w;
  const auto id = w.add_topic("pairs", {{UlogType::uint64, "timestamp"},
                                        {UlogType::float64, "ab"},
                                        {UlogType::float64, "bc"},
                                        {UlogType::float64, "ca"}});
  for (std::size_t i = 0; i < 2000; ++i) {
    const double k = static_cast<double>(i);
    const double a = std::sin(1.3 * k), b = 2.0 * std::sin(2.9 * k + 1.0), c = 0.5 * std::sin(5.1 * k + 2.0);
    const std::vector<double> row{1e6 + 1e4 * k, a - b, b - c, c - a};
    w.data(id, row);
  }
  return w.bytes();
}

TEST(UlogRecordCli, StabilityAdevHatFitAndReportNeedNoTemporaryFile) {
  const fs::path dir = scratch_dir();
  write_file(dir / "w.ulg", warmup_ulog());
  write_file(dir / "p.ulg", pairs_ulog());
  const std::string w = q(dir / "w.ulg");
  ASSERT_EQ(run_resotherm("calibrate --input " + w + calibrate_args + q(dir / "m.json")).status, 0);
  setenv("TMPDIR", (dir / "no-such-folder").c_str(), 1);
  const auto s = run_resotherm("stability --input " + w + " --topic sensor_gyro --col x --tau 5");
  const auto a = run_resotherm("adev --input " + w + " --topic sensor_gyro --col x --stat mdev --json");
  const auto d = run_resotherm("adev --input " + w + " --topic sensor_gyro --col x --dynamic --window 10");
  const auto h = run_resotherm("hat --input " + q(dir / "p.ulg") + " --topic pairs --cols ab,bc,ca --taus 0.01,0.1");
  const auto f = run_resotherm("fit --input " + w + " --topic sensor_gyro --x temperature --y x --json");
  const auto r = run_resotherm("report --model " + q(dir / "m.json") + " --chamber " + w + " --run " + w +
                               " --topic sensor_gyro --temp-col temperature --out " + q(dir / "report"));
  unsetenv("TMPDIR");
  const std::string topic = (dir / "w.ulg").string() + ": topic sensor_gyro:0";
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.out.find("bias stability of column 'x' in " + topic + "\n"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("400 at tau0 = 0.1 s (from time column 'timestamp')"), std::string::npos) << s.out;
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.out.find("\"input\": \"" + topic + "\""), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("\"deviation\": \"radps\""), std::string::npos) << a.out;
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(d.out.rfind("dynamic overlapping Allan deviation of rate column 'x' in " + topic + ": windows of 100 samples", 0),
            0u)
      << d.out;
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_NE(h.out.find("(c-a) in " + (dir / "p.ulg").string() + ": topic pairs:0\n2000 samples, tau0 = 0.01 s"),
            std::string::npos)
      << h.out;
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_NE(f.out.find("\"input\": \"" + topic + "\""), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("\"n_points\": 400"), std::string::npos) << f.out;
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("run of 400 samples"), std::string::npos) << r.out;
  const std::string html = read_file(dir / "report" / "index.html");
  // The run named with its topic, linked to the log beside the report.
  EXPECT_NE(html.find("<dt>run</dt><dd><a href=\"../w.ulg\">" + topic + "</a></dd>"), std::string::npos);
  EXPECT_EQ(html.find("resotherm-ulog"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "no-such-folder"));
}

// Three gyro axes as sensor_gyro (x, y, z rad/s, white noise of SD 1e-3,
// 2e-3 and 0.5e-3 about small biases), 2000 rows at 100 Hz.
std::string three_axis_ulog() {
  std::mt19937_64 gen(7);
  std::normal_distribution<double> white(0.0, 1.0);
  resotherm::io::UlogWriter w;
  const auto id = w.add_topic("sensor_gyro", {{UlogType::uint64, "timestamp"},
                                              {UlogType::float32, "x"},
                                              {UlogType::float32, "y"},
                                              {UlogType::float32, "z"},
                                              {UlogType::float32, "temperature"}});
  for (std::size_t i = 0; i < 2000; ++i) {
    const double k = static_cast<double>(i);
    const double x = 0.01 + 1e-3 * white(gen), y = -0.02 + 2e-3 * white(gen), z = 0.005 + 0.5e-3 * white(gen);
    const std::vector<double> row{1e6 + 1e4 * k, x, y, z, 30.0};
    w.data(id, row);
  }
  return w.bytes();
}

// adev of several PX4 gyro fields: each column in rad/s, as one alone is.
TEST(UlogRecordCli, AdevOfThreeGyroFieldsIsInRadPerS) {
  const fs::path dir = scratch_dir();
  write_file(dir / "g.ulg", three_axis_ulog());
  const auto a = run_resotherm("adev --input " + q(dir / "g.ulg") + " --topic sensor_gyro --col x,y,z");
  ASSERT_EQ(a.status, 0) << a.err;
  std::size_t radps = 0;
  for (std::size_t at = a.out.find("oadev_radps"); at != std::string::npos; at = a.out.find("oadev_radps", at + 1)) ++radps;
  EXPECT_EQ(radps, 3u) << a.out;
  EXPECT_EQ(a.out.find("column unit"), std::string::npos) << a.out;
}

// noise reads a ULog topic as adev does: in memory, PX4's gyro fields in rad/s,
// its text and the filter's file naming the topic instance as adev's do.
TEST(UlogRecordCli, NoiseOfThreeGyroFieldsNeedsNoTemporaryFile) {
  const fs::path dir = scratch_dir();
  write_file(dir / "g.ulg", three_axis_ulog());
  setenv("TMPDIR", (dir / "no-such-folder").c_str(), 1);
  const auto n = run_resotherm("noise --input " + q(dir / "g.ulg") + " --topic sensor_gyro --col x,y,z");
  const auto k = run_resotherm("noise --input " + q(dir / "g.ulg") + " --topic sensor_gyro --col x,y,z --format kalibr");
  unsetenv("TMPDIR");
  ASSERT_EQ(n.status, 0) << n.err;
  for (const char* axis : {"x", "y", "z"})
    EXPECT_NE(n.out.find(std::string("column '") + axis + "' (radps) of " + (dir / "g.ulg").string() +
                         ": topic sensor_gyro:0: 2000 samples, tau0 = 0.01 s (from time column 'timestamp')"),
              std::string::npos)
        << n.out;
  // A filter's file needs a known unit: rad/s is one.
  ASSERT_EQ(k.status, 0) << k.err;
  EXPECT_NE(k.out.find("gyroscope_noise_density:"), std::string::npos) << k.out;
  EXPECT_NE(k.out.find("from resotherm noise: " + (dir / "g.ulg").string() + ": topic sensor_gyro:0 columns x,y,z"),
            std::string::npos)
      << k.out;
  EXPECT_FALSE(fs::exists(dir / "no-such-folder"));
  // Without a topic a ULog is refused as the other commands refuse it.
  const auto none = run_resotherm("noise --input " + q(dir / "g.ulg") + " --col x");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("g.ulg is a ULog: give --topic NAME[:INSTANCE]"), std::string::npos) << none.err;
}

TEST(UlogRecordCli, BadDataIsNamedByTopicRowAndField) {
  const fs::path dir = scratch_dir();
  write_file(dir / "nan.ulg", warmup_ulog(41, NAN));
  expect_one_line_error(run_resotherm("calibrate --input " + q(dir / "nan.ulg") + calibrate_args + q(dir / "m.json")),
                        "nan.ulg: topic sensor_gyro:0, row 42: column 'x': 'nan' is");
  write_file(dir / "ok.ulg", warmup_ulog());
  ASSERT_EQ(run_resotherm("calibrate --input " + q(dir / "ok.ulg") + calibrate_args + q(dir / "m.json")).status, 0);
  write_file(dir / "inf.ulg", warmup_ulog(9, INFINITY));
  expect_one_line_error(run_resotherm("compensate --model " + q(dir / "m.json") + " --input " + q(dir / "inf.ulg") +
                                      " --topic sensor_gyro --rate-col x --out " + q(dir / "c.csv")),
                        "inf.ulg: topic sensor_gyro:0, row 10: column 'x': 'inf' is");
  EXPECT_FALSE(fs::exists(dir / "c.csv"));
  write_file(dir / "time.ulg", warmup_ulog(200, 0.03, true));
  expect_one_line_error(run_resotherm("compensate --model " + q(dir / "m.json") + " --input " + q(dir / "time.ulg") +
                                      " --topic sensor_gyro --rate-col x --out " + q(dir / "c.csv")),
                        "time.ulg: topic sensor_gyro:0, row 201: column 'timestamp': time does not increase (");
  expect_one_line_error(run_resotherm("calibrate --input " + q(dir / "ok.ulg") +
                                      " --topic sensor_gyro --sensor-col temp --rate-col x --out " + q(dir / "m2.json")),
                        "ok.ulg: topic sensor_gyro:0: no field 'temp' (fields: timestamp, device_id, x, temperature)");
  // The commands that read the rate, fit or report a run: the same words.
  const std::string nan = q(dir / "nan.ulg");
  const std::string at_42 = "nan.ulg: topic sensor_gyro:0, row 42: column 'x': 'nan' is";
  expect_one_line_error(run_resotherm("stability --input " + nan + " --topic sensor_gyro --col x --tau 5"), at_42);
  expect_one_line_error(run_resotherm("adev --input " + nan + " --topic sensor_gyro --col x"), at_42);
  expect_one_line_error(run_resotherm("fit --input " + nan + " --topic sensor_gyro --x temperature --y x"), at_42);
  expect_one_line_error(run_resotherm("report --model " + q(dir / "m.json") + " --run " + nan +
                                      " --topic sensor_gyro --out " + q(dir / "report")),
                        at_42);
  EXPECT_FALSE(fs::exists(dir / "report"));
  // --missing skip: the NaN is a missing sample, which only gradev takes.
  expect_one_line_error(run_resotherm("adev --input " + nan + " --topic sensor_gyro --col x --missing skip"),
                        "nan.ulg: topic sensor_gyro:0, row 42: column 'x': 1 missing samples (1 empty or NaN cells, 0 "
                        "filled in for gaps of the time column), the first here: only --stat gradev");
  // A repeated time followed by a double step: a coarse clock's tick, kept and told by its row.
  const auto t = run_resotherm("stability --input " + q(dir / "time.ulg") + " --topic sensor_gyro --col x --tau 5");
  EXPECT_EQ(t.status, 0) << t.err;
  EXPECT_EQ(t.err, "resotherm stability: note: 1 of 400 rows repeat the time of the row before (the first at row 201): 1 "
                   "a tick of a coarse clock, the step after it two samples long (kept)\n");
}

}  // namespace
