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
#include "resotherm/workflow/request_error.hpp"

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
  const RateRecord file = read_rate_record(source);
  const std::vector<RateRecord> memory = rate_records(log.arrays());
  ASSERT_EQ(memory.size(), 1u);
  EXPECT_EQ(memory[0].tau0_s, file.tau0_s);
  EXPECT_EQ(memory[0].y, file.y);
  EXPECT_EQ(memory[0].unit, "dph");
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
  const RateRecord file = read_rate_record(source);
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
