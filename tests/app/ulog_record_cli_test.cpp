// calibrate and compensate read a ULog topic into memory: no temporary file
// is created (TMPDIR pointing nowhere changes nothing), and bad data is
// named by log, topic, row and field without any rewriting of messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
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
}

}  // namespace
