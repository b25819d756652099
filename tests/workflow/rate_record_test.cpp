#include "resotherm/workflow/rate_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/ulog_writer.hpp"
#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/workflow/rate_input.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "support/cli.hpp"

namespace resotherm::workflow {
namespace {

namespace fs = std::filesystem;

// A jittered 100 Hz clock and a rate column, in memory and as a CSV (the
// shortest text that reads back to each double).
struct Log {
  std::vector<double> t, y;
  fs::path path;
  explicit Log(const std::string& name, std::size_t n = 500) {
    for (std::size_t i = 0; i < n; ++i) {
      t.push_back(0.01 * static_cast<double>(i) + 1e-5 * std::sin(static_cast<double>(i)));
      y.push_back(3.0 + std::cos(0.37 * static_cast<double>(i)));
    }
    path = fs::temp_directory_path() / name;
    write();
  }
  void write() const {
    std::ofstream f(path);
    f << "time_s,rate_dph\n";
    for (std::size_t i = 0; i < t.size(); ++i) f << fmt::format("{},{}\n", t[i], y[i]);
  }
  ~Log() { fs::remove(path); }
  RateArrays arrays() const {
    RateArrays a;
    a.columns = {"rate_dph"};
    a.values = {y};
    a.time_s = t;
    return a;
  }
};

std::string message_of(RateArrays a) {
  try {
    rate_records(std::move(a));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(RateArrays, AreTheFilesRecordToTheBit) {
  const Log log("rate_arrays_same.csv");
  RateSource source;
  source.input = log.path.string();
  const RateRecord file = read_rate_input(source, {source.column})[0];
  const std::vector<RateRecord> memory = rate_records(log.arrays());
  ASSERT_EQ(memory.size(), 1u);
  EXPECT_EQ(memory[0].tau0_s, file.tau0_s);
  EXPECT_EQ(memory[0].y, file.y);
  EXPECT_EQ(memory[0].unit, (model::RateUnitLabel{core::RateUnit::deg_per_h, {}}));
  EXPECT_EQ(memory[0].tau0_source, file.tau0_source);
  EXPECT_EQ(memory[0].path, "data");
}

TEST(RateArrays, ARepeatedRowIsDroppedAsTheFileReaderDropsIt) {
  Log log("rate_arrays_repeat.csv");
  log.t.insert(log.t.begin() + 100, log.t[99]);
  log.y.insert(log.y.begin() + 100, log.y[99]);
  log.write();
  RateSource source;
  source.input = log.path.string();
  const RateRecord file = read_rate_input(source, {source.column})[0];
  const RateRecord memory = rate_records(log.arrays())[0];
  EXPECT_EQ(memory.y, file.y);
  EXPECT_EQ(memory.y.size(), 500u);
  EXPECT_EQ(memory.tau0_s, file.tau0_s);
  ASSERT_EQ(memory.notes.size(), 1u);
  EXPECT_NE(memory.notes[0].find("(the first at data['time_s'][100])"), std::string::npos) << memory.notes[0];
}

TEST(RateArrays, BadValuesAreNamedByColumnAndRow) {
  Log log("rate_arrays_bad.csv");
  RateArrays a = log.arrays();
  a.values[0][7] = 1e200;
  EXPECT_EQ(message_of(a).rfind("data['rate_dph'][7]: 1e+200 is too large for the statistics", 0), 0u) << message_of(a);
  a = log.arrays();
  a.values[0][3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message_of(a), "data['rate_dph'][3]: nan is not a finite number (a missing sample: --missing skip)");
  a.skip_missing = true;
  EXPECT_EQ(rate_records(a)[0].missing_cells, 1u);
  a = log.arrays();
  a.time_s[300] += 0.5;
  EXPECT_EQ(message_of(a).rfind("data['time_s'][300]: time step", 0), 0u) << message_of(a);
  a = log.arrays();
  a.time_s.clear();
  EXPECT_THROW(rate_records(a), UnknownSampleInterval);
  a.rate_hz = 0.0;
  EXPECT_THROW(rate_records(a), RequestError);
  a.rate_hz = 100.0;
  const RateRecord r = rate_records(a)[0];
  EXPECT_EQ(r.tau0_s, 0.01);
  EXPECT_EQ(r.tau0_source, "rate_hz 100");
}

TEST(RateArrays, OneArrayNamedAsItsLabelIsNamedByIndexAlone) {
  RateArrays a;
  a.label = "rate";
  a.columns = {"rate"};
  a.values = {{1.0, 2.0, std::numeric_limits<double>::infinity()}};
  a.rate_hz = 10.0;
  EXPECT_EQ(message_of(a), "rate[2]: inf is not a finite number");
}

}  // namespace
}  // namespace resotherm::workflow

namespace resotherm::workflow {
namespace {

// The Log's columns as a log in memory, as a ULog topic is one.
LogRecord log_record(const std::vector<double>& t, const std::vector<double>& y) {
  LogRecord r;
  r.source = "w.ulg: topic probe:0";
  r.column_word = "field";
  r.names = {"time_s", "rate_dph"};
  r.values = {t, y};
  return r;
}

std::string message_of(const LogRecord& log, const RateSource& source) {
  try {
    rate_records(log, source, {source.column});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(RateLogRecord, IsTheFilesRecordToTheBit) {
  Log log("rate_log_record_same.csv");
  log.t.insert(log.t.begin() + 100, log.t[99]);  // a row written twice: dropped by both
  log.y.insert(log.y.begin() + 100, log.y[99]);
  log.write();
  RateSource source;
  source.input = log.path.string();
  const RateRecord file = read_rate_input(source, {source.column})[0];
  const RateRecord memory = rate_records(log_record(log.t, log.y), source, {"rate_dph"})[0];
  EXPECT_EQ(memory.y, file.y);
  EXPECT_EQ(memory.tau0_s, file.tau0_s);
  EXPECT_EQ(memory.tau0_source, file.tau0_source);
  EXPECT_EQ(memory.unit, (model::RateUnitLabel{core::RateUnit::deg_per_h, {}}));
  EXPECT_EQ(memory.path, "w.ulg: topic probe:0");
  ASSERT_EQ(memory.notes.size(), 1u);
  EXPECT_NE(memory.notes[0].find("(the first at row 101)"), std::string::npos) << memory.notes[0];
}

TEST(RateLogRecord, BadRowsAndMissingSamplesAreNamedByRow) {
  const Log log("rate_log_record_bad.csv");
  RateSource source;
  std::vector<double> y = log.y;
  y[7] = 1e200;
  EXPECT_EQ(message_of(log_record(log.t, y), source)
                .rfind("w.ulg: topic probe:0, row 8: column 'rate_dph': 1e+200 is too large for the statistics", 0),
            0u)
      << message_of(log_record(log.t, y), source);
  y = log.y;
  y[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message_of(log_record(log.t, y), source), "w.ulg: topic probe:0, row 4: column 'rate_dph': 'nan' is NaN");
  // A missing sample: its row in messages, the line of the log's CSV (`convert`) in the record.
  source.skip_missing = true;
  const RateRecord r = rate_records(log_record(log.t, y), source, {"rate_dph"})[0];
  EXPECT_EQ(r.missing_cells, 1u);
  EXPECT_EQ(r.first_missing_at, "w.ulg: topic probe:0, row 4");
  EXPECT_EQ(r.first_missing_line, 5u);
  source.skip_missing = false;
  std::vector<double> t = log.t;
  t[300] += 0.5;
  EXPECT_EQ(message_of(log_record(t, log.y), source).rfind("w.ulg: topic probe:0, row 301: column 'time_s': time step", 0),
            0u)
      << message_of(log_record(t, log.y), source);
  source.column = "rate";
  EXPECT_EQ(message_of(log_record(log.t, log.y), source),
            "w.ulg: topic probe:0: no field 'rate' (fields: time_s, rate_dph)");
}

// The unit a record carries: the column name's suffix, PX4's rad/s for a
// gyro field of a ULog topic, or --unit's text (a spelling the table knows
// is that unit, other text its description).
TEST(RateRecordUnit, ComesFromTheSuffixPx4OrTheOption) {
  const fs::path dir = test::scratch_dir();
  test::write_file(dir / "r.csv", "time_s,gx_rads,rate_comp\n0,1,4\n0.1,2,5\n0.2,3,6\n");
  RateSource csv;
  csv.input = (dir / "r.csv").string();
  const std::vector<RateRecord> read = read_rate_records(csv, {"gx_rads", "rate_comp"});
  EXPECT_EQ(read[0].unit, (model::RateUnitLabel{core::RateUnit::rad_per_s, {}}));
  EXPECT_EQ(read[0].unit_label(), "radps");
  EXPECT_EQ(read[1].unit, model::RateUnitLabel{});
  EXPECT_EQ(read[1].unit_label(), "column unit");

  io::UlogWriter w;
  const auto id = w.add_topic("sensor_gyro", {{io::UlogType::uint64, "timestamp"}, {io::UlogType::float32, "x"}});
  for (double t_us : {1000000.0, 1100000.0, 1200000.0}) {
    const double row[] = {t_us, t_us * 1e-7};
    w.data(id, row);
  }
  test::write_file(dir / "g.ulg", w.bytes());
  RateSource px4;
  px4.input = (dir / "g.ulg").string();
  px4.topic = "sensor_gyro";
  px4.column = "x";
  EXPECT_EQ(read_rate_input(px4, {"x"})[0].unit, (model::RateUnitLabel{core::RateUnit::rad_per_s, {}}));

  // Several columns (adev --col x,y,z): rad/s when each is a PX4 gyro field,
  // unknown when one is not.
  io::UlogWriter w3;
  const auto id3 = w3.add_topic("sensor_gyro", {{io::UlogType::uint64, "timestamp"},
                                                {io::UlogType::float32, "x"},
                                                {io::UlogType::float32, "y"},
                                                {io::UlogType::float32, "z"},
                                                {io::UlogType::float32, "temperature"}});
  for (double t_us : {1000000.0, 1100000.0, 1200000.0}) {
    const double row[] = {t_us, t_us * 1e-7, t_us * 2e-7, t_us * 3e-7, 30.0 + t_us * 1e-6};
    w3.data(id3, row);
  }
  test::write_file(dir / "g3.ulg", w3.bytes());
  RateSource xyz;
  xyz.input = (dir / "g3.ulg").string();
  xyz.topic = "sensor_gyro";
  xyz.column = "x,y,z";  // as adev's --col gives it
  const std::vector<RateRecord> three = read_rate_input(xyz, {"x", "y", "z"});
  ASSERT_EQ(three.size(), 3u);
  for (const RateRecord& r : three) {
    EXPECT_EQ(r.unit, (model::RateUnitLabel{core::RateUnit::rad_per_s, {}})) << r.column;
    EXPECT_EQ(r.unit_label(), "radps") << r.column;
  }
  for (const RateRecord& r : read_rate_input(xyz, {"x", "temperature"})) EXPECT_EQ(r.unit, model::RateUnitLabel{}) << r.column;

  px4.unit = model::rate_unit_label("LSB");  // --unit LSB
  const RateRecord lsb = read_rate_input(px4, {"x"})[0];
  EXPECT_EQ(lsb.unit, (model::RateUnitLabel{core::RateUnit::unknown, "LSB"}));
  EXPECT_EQ(lsb.unit_label(), "LSB");
  csv.unit = model::rate_unit_label("LSB");
  EXPECT_EQ(read_rate_records(csv, {"gx_rads"})[0].unit, (model::RateUnitLabel{core::RateUnit::unknown, "LSB"}));
  csv.unit = model::rate_unit_label("deg/h");
  EXPECT_EQ(read_rate_records(csv, {"gx_rads"})[0].unit, (model::RateUnitLabel{core::RateUnit::deg_per_h, {}}));
}

}  // namespace
}  // namespace resotherm::workflow
