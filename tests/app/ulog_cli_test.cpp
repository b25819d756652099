// PX4 ULog input on the command line: inspect, convert, and calibrate / adev
// / stability reading a topic of a ULog the simulator writes.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "resotherm/io/ulog_writer.hpp"
#include "support/cli.hpp"

namespace {

using namespace resotherm::test;
namespace fs = std::filesystem;

const std::string small_ulg = shared_data("real/ulog/sample_log_small.ulg");

// A CSV's header and its cells as doubles.
struct Csv {
  std::string header;
  std::vector<std::vector<double>> rows;
};
Csv parse_csv(const std::string& text) {
  Csv c;
  std::istringstream in(text);
  std::getline(in, c.header);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::size_t from = 0;
    while (from <= line.size()) {
      const std::size_t comma = std::min(line.find(',', from), line.size());
      double v = 0;
      std::from_chars(line.data() + from, line.data() + comma, v);
      row.push_back(v);
      from = comma + 1;
    }
    c.rows.push_back(std::move(row));
  }
  return c;
}

// One line on stderr, naming `what`, exit 1.
void expect_one_line_error(const RunResult& r, const std::string& what) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(UlogCli, InspectListsTopicsInstancesFieldsRowsAndRates) {
  const auto r = run_resotherm("inspect " + q(small_ulg));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("70 topic instances with data"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sensor_gyro:1  6 rows  1.00001 Hz  4.99996 s\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("device_id uint32_t = 3670050, x float, y float, z float, temperature float"), std::string::npos);
  EXPECT_NE(r.out.find("sensor_combined:0  1298 rows  199.657 Hz  6.49615 s\n  timestamp uint64_t, gyro_rad[0] float"),
            std::string::npos);
}

// The command that runs pyulog's ulog2csv on `topic` of `ulog` into `dir`
// (as DIR/NAME_TOPIC_0.csv); empty where pyulog or numpy cannot run.
std::string ulog2csv(const fs::path& ulog, const std::string& topic, const fs::path& dir) {
  const std::string pyulog = std::string(RESOTHERM_SHARED_DIR) + "/ref/pyulog";
  std::string py;
  for (const char* p : {"/usr/bin/python3", "python3"})
    if (py.empty() && std::system((std::string(p) + " -c 'import numpy' >/dev/null 2>&1").c_str()) == 0) py = p;
  if (py.empty() || !fs::exists(pyulog + "/pyulog/ulog2csv.py")) return {};
  return "cd " + q(dir) + " && PYTHONPATH=" + q(pyulog) + " " + py +
         " -c 'import sys; from pyulog.ulog2csv import convert_ulog2csv as c; "
         "c(sys.argv[1], sys.argv[2], sys.argv[3], \",\", None, None)' " +
         q(ulog) + " " + topic + " " + q(dir) + " >/dev/null";
}

TEST(UlogCli, InspectCsvGivesRowsDelimiterAndUnitsFromNames) {
  const auto dir = scratch_dir();
  write_file(dir / "log.csv", "time_s;freq_hz;rate_dph;case_temp_c;note\n0;1;2;3;4\n1;1;2;3;4\n");
  const auto r = run_resotherm("inspect " + q(dir / "log.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("CSV, 5 columns, 2 rows, semicolon delimiter"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("time_s       s\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("freq_hz      Hz\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rate_dph     °/h\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("case_temp_c  °C\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note         -\n"), std::string::npos) << r.out;
}

TEST(UlogCli, ConvertWritesTheTopicAsUlog2csvDoes) {
  const auto dir = scratch_dir();
  const auto out = dir / "gyro1.csv";
  const auto r = run_resotherm("convert --input " + q(small_ulg) + " --topic sensor_gyro:1 --out " + q(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = read_file(out);
  EXPECT_EQ(text.substr(0, text.find('\n') + 1), "timestamp,timestamp_sample,device_id,x,y,z,temperature,error_count\n");
  // Integers as integers, floats in their shortest form.
  EXPECT_NE(text.find("\n21311176,21310770,3670050,0.017656758,-0.00042610578,-0.006178534,28.246023,0\n"),
            std::string::npos)
      << text;
  // pyulog's own ulog2csv, where it can run: the same header and values.
  const std::string cmd = ulog2csv(small_ulg, "sensor_combined", dir);
  if (cmd.empty()) GTEST_SKIP() << "pyulog or numpy not available";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ASSERT_EQ(run_resotherm("convert --input " + q(small_ulg) + " --topic sensor_combined --out " + q(dir / "sc.csv")).status, 0);
  const Csv ours = parse_csv(read_file(dir / "sc.csv"));
  const Csv theirs = parse_csv(read_file(dir / "sample_log_small_sensor_combined_0.csv"));
  EXPECT_EQ(ours.header, theirs.header);
  ASSERT_EQ(ours.rows.size(), 1298u);
  EXPECT_EQ(ours.rows, theirs.rows);
}

// The simulator's ULog (two topics) read by the reference reader: every
// format in the definitions section, so pyulog finds both topics, with
// the values convert writes.
TEST(UlogCli, PyulogReadsTheSimulatorsLogAsConvertDoes) {
  const auto dir = scratch_dir();
  ASSERT_EQ(run_resotherm("simulate --scenario paper-static --duration 50 --out " + q(dir / "sim.ulg")).status, 0);
  for (const char* topic : {"sensor_gyro", "resotherm_sim"}) {
    const std::string cmd = ulog2csv(dir / "sim.ulg", topic, dir);
    if (cmd.empty()) GTEST_SKIP() << "pyulog or numpy not available";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const fs::path ours = dir / (std::string(topic) + ".csv");
    ASSERT_EQ(run_resotherm("convert --input " + q(dir / "sim.ulg") + " --topic " + topic + " --out " + q(ours)).status, 0);
    const Csv a = parse_csv(read_file(ours));
    const Csv b = parse_csv(read_file(dir / ("sim_" + std::string(topic) + "_0.csv")));
    EXPECT_EQ(a.header, b.header) << topic;
    EXPECT_EQ(a.rows.size(), 501u) << topic;  // 50 s at 10 Hz
    EXPECT_EQ(a.rows, b.rows) << topic;
  }
}

TEST(UlogCli, BadTopicsFieldsAndFilesAreOneLineErrorsAndWriteNothing) {
  const auto dir = scratch_dir();
  const auto out = dir / "out.csv";
  write_file(out, "precious\n");
  expect_one_line_error(run_resotherm("convert --input " + q(small_ulg) + " --topic sensor_gyro:3 --out " + q(out)),
                        "sample_log_small.ulg: topic 'sensor_gyro' has no instance 3 (instances with data: 0, 1, 2)");
  expect_one_line_error(run_resotherm("convert --input " + q(small_ulg) + " --topic gyro --out " + q(out)),
                        "sample_log_small.ulg: no topic 'gyro' with data");
  expect_one_line_error(run_resotherm("stability --input " + q(small_ulg) + " --col x"),
                        "sample_log_small.ulg is a ULog: give --topic NAME[:INSTANCE]");
  expect_one_line_error(run_resotherm("adev --input " + q(small_ulg) + " --topic sensor_gyro --col rate_dph"),
                        "sample_log_small.ulg: topic sensor_gyro:0: no field 'rate_dph' (fields: timestamp,");
  expect_one_line_error(run_resotherm("fit --input " + q(small_ulg) + " --topic sensor_gyro:2 --x temperature --y gx"),
                        "sample_log_small.ulg: topic sensor_gyro:2: no field 'gx'");
  const std::string bytes = read_file(small_ulg);
  write_file(dir / "cut.ulg", bytes.substr(0, bytes.size() / 2));
  expect_one_line_error(run_resotherm("convert --input " + q(dir / "cut.ulg") + " --topic sensor_gyro --out " + q(out)),
                        "cut.ulg: byte ");
  resotherm::io::UlogWriter empty;
  (void)empty.add_topic("sensor_gyro", {{resotherm::io::UlogType::uint64, "timestamp"}, {resotherm::io::UlogType::float32, "x"}});
  write_file(dir / "empty.ulg", empty.bytes());
  expect_one_line_error(run_resotherm("calibrate --input " + q(dir / "empty.ulg") + " --topic sensor_gyro --sensor-col x "
                                      "--rate-col x --out " + q(dir / "m.json")),
                        "empty.ulg: no data");
  EXPECT_FALSE(fs::exists(dir / "m.json"));
  EXPECT_EQ(read_file(out), "precious\n");
  // --topic on a CSV is bad usage.
  EXPECT_EQ(run_resotherm("stability --input " + q(out) + " --topic sensor_gyro --col x --rate-hz 1").status, 2);
}

// A warm-up of a three-axis gyro as PX4 would log it, written by the simulator.
struct WarmupLog {
  fs::path dir, ulg;
};
WarmupLog simulated_warmup() {
  WarmupLog w{scratch_dir(), {}};
  w.ulg = w.dir / "warmup.ulg";
  const auto r = run_resotherm("simulate --scenario three-axis --duration 20000 --seed 4 --out " + q(w.ulg));
  EXPECT_EQ(r.status, 0) << r.err;
  return w;
}

TEST(UlogCli, SimulatedUlogHoldsTheCsvsColumnsAndSensorGyro) {
  const auto w = simulated_warmup();
  ASSERT_EQ(run_resotherm("simulate --scenario three-axis --duration 20000 --seed 4 --out " + q(w.dir / "w.csv")).status, 0);
  ASSERT_EQ(run_resotherm("convert --input " + q(w.ulg) + " --topic resotherm_sim --out " + q(w.dir / "sim.csv")).status, 0);
  ASSERT_EQ(run_resotherm("convert --input " + q(w.ulg) + " --topic sensor_gyro --out " + q(w.dir / "g.csv")).status, 0);
  const Csv csv = parse_csv(read_file(w.dir / "w.csv")), sim = parse_csv(read_file(w.dir / "sim.csv")),
            gyro = parse_csv(read_file(w.dir / "g.csv"));
  EXPECT_EQ(sim.header, "timestamp," + csv.header);
  EXPECT_EQ(gyro.header, "timestamp,device_id,x,y,z,temperature");
  ASSERT_EQ(sim.rows.size(), csv.rows.size());
  ASSERT_EQ(gyro.rows.size(), csv.rows.size());
  ASSERT_EQ(csv.header.substr(0, 97),
            "time_s,chamber_temp_c,case_temp_c,freq_x_hz,rate_x_dph,freq_y_hz,rate_y_dph,freq_z_hz,rate_z_dph,");
  const double rad_per_deg_h = 3.14159265358979323846 / 180.0 / 3600.0;
  auto as_float = [](double v) { return static_cast<float>(v); };
  for (std::size_t i = 0; i < csv.rows.size(); i += 97) {
    EXPECT_EQ(std::vector<double>(sim.rows[i].begin() + 1, sim.rows[i].end()), csv.rows[i]) << i;
    EXPECT_EQ(gyro.rows[i][0], csv.rows[i][0] * 1e6);
    EXPECT_EQ(gyro.rows[i][1], 1310988);
    // x, y, z: rate_x/y/z_dph in rad/s, as floats; temperature: the case sensor.
    EXPECT_EQ(as_float(gyro.rows[i][2]), as_float(csv.rows[i][4] * rad_per_deg_h)) << i;
    EXPECT_EQ(as_float(gyro.rows[i][3]), as_float(csv.rows[i][6] * rad_per_deg_h)) << i;
    EXPECT_EQ(as_float(gyro.rows[i][4]), as_float(csv.rows[i][8] * rad_per_deg_h)) << i;
    EXPECT_EQ(as_float(gyro.rows[i][5]), as_float(csv.rows[i][2])) << i;
  }
}

TEST(UlogCli, CalibrateSensorGyroOfAWarmupUlogAsItsCsv) {
  const auto w = simulated_warmup();
  const auto before = std::distance(fs::directory_iterator(w.dir), fs::directory_iterator{});
  setenv("TMPDIR", w.dir.c_str(), 1);  // where a temporary file would go: none is left there
  const auto r = run_resotherm("calibrate --input " + q(w.ulg) + " --topic sensor_gyro --sensor-col temperature "
                               "--rate-col x,y,z --bias-order 2 --out " + q(w.dir / "m.json"));
  unsetenv("TMPDIR");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(w.dir), fs::directory_iterator{}), before + 1);  // m.json only
  EXPECT_NE(r.out.find("Axis x (20001 rows of " + w.ulg.string() + ": topic sensor_gyro:0)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("resotherm-ulog"), std::string::npos) << r.out;
  const auto m = nlohmann::json::parse(read_file(w.dir / "m.json"));
  EXPECT_EQ(m["provenance"]["input"], w.ulg.string());
  EXPECT_EQ(m["provenance"]["columns"]["time"], "timestamp");
  EXPECT_EQ(m["provenance"]["options"]["ulog_topic"], "sensor_gyro:0");
  EXPECT_EQ(m["provenance"]["options"]["ulog_device_id"], "1310988");
  EXPECT_EQ(m["units"]["rate"], "rad/s");
  EXPECT_EQ(m["provenance"]["options"]["time_unit"], "us");
  ASSERT_EQ(m["axes"].size(), 3u);
  // The same calibration from the converted CSV, told its units.
  ASSERT_EQ(run_resotherm("convert --input " + q(w.ulg) + " --topic sensor_gyro --out " + q(w.dir / "g.csv")).status, 0);
  const auto c = run_resotherm("calibrate --input " + q(w.dir / "g.csv") + " --sensor-col temperature --rate-col x,y,z "
                               "--bias-order 2 --time-col timestamp --time-unit us --rate-unit radps --out " +
                               q(w.dir / "c.json"));
  ASSERT_EQ(c.status, 0) << c.err;
  const auto mc = nlohmann::json::parse(read_file(w.dir / "c.json"));
  for (std::size_t a = 0; a < 3; ++a)
    EXPECT_EQ(m["axes"][a]["bias"]["coefficients"], mc["axes"][a]["bias"]["coefficients"]) << a;
  // Compensated from the ULog: the topic's fields, then one column per axis.
  const auto comp = run_resotherm("compensate --model " + q(w.dir / "m.json") + " --input " + q(w.ulg) +
                                  " --topic sensor_gyro --out " + q(w.dir / "comp.csv"));
  ASSERT_EQ(comp.status, 0) << comp.err;
  const Csv out = parse_csv(read_file(w.dir / "comp.csv"));
  EXPECT_EQ(out.header, "timestamp,device_id,x,y,z,temperature,x_comp,y_comp,z_comp");
  EXPECT_EQ(out.rows.size(), 20001u);
}

TEST(UlogCli, AdevAndStabilityReadTimestampInMicroseconds) {
  const auto w = simulated_warmup();
  const auto a = run_resotherm("adev --input " + q(w.ulg) + " --topic sensor_gyro --col z --taus 1,10,100 --json");
  ASSERT_EQ(a.status, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["tau_s"], (std::vector<double>{1, 10, 100}));
  EXPECT_EQ(j["units"]["deviation"], "radps") << a.out;
  // The same from the converted CSV with the rate given: 1 Hz.
  ASSERT_EQ(run_resotherm("convert --input " + q(w.ulg) + " --topic sensor_gyro --out " + q(w.dir / "g.csv")).status, 0);
  const auto b = run_resotherm("adev --input " + q(w.dir / "g.csv") + " --col z --rate-hz 1 --taus 1,10,100 --json");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(j["adev"], nlohmann::json::parse(b.out)["adev"]);
  const auto s = run_resotherm("stability --input " + q(w.ulg) + " --topic sensor_gyro --col x --tau 100");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.out.find("at tau0 = 1 s (from time column 'timestamp')"), std::string::npos) << s.out;
}

}  // namespace

namespace {

TEST(UlogCli, BatchCalibratesAFolderOfUlogs) {
  const auto dir = scratch_dir();
  fs::create_directories(dir / "lot");
  for (int seed : {1, 2})
    ASSERT_EQ(run_resotherm("simulate --scenario mems-die-sensor --duration 6000 --seed " + std::to_string(seed) +
                            " --out " + q(dir / "lot" / ("U00" + std::to_string(seed) + ".ulg")))
                  .status,
              0);
  const auto r = run_resotherm("batch --input-dir " + q(dir / "lot") + " --pattern '*.ulg' --topic sensor_gyro "
                               "--sensor-col temperature --rate-col x --db sqlite:" + (dir / "line.db").string());
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("2 units: 2 calibrated, 0 failed"), std::string::npos) << r.out;
  const auto bad = run_resotherm("batch --input-dir " + q(dir / "lot") + " --pattern '*.ulg' --sensor-col temperature "
                                 "--rate-col x --db sqlite:" + (dir / "line2.db").string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("U001.ulg is a ULog: give --topic NAME[:INSTANCE]"), std::string::npos) << bad.out;
}

}  // namespace
