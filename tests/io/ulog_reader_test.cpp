#include "resotherm/io/ulog_reader.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/ulog_writer.hpp"
#include "support/cli.hpp"

namespace {

using resotherm::io::DataError;
using resotherm::io::UlogLog;
using resotherm::io::UlogType;
using resotherm::io::UlogWriter;
using resotherm::test::read_file;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

std::string real_ulog(const std::string& name) { return resotherm::test::shared_data("real/ulog/" + name); }

const char* const real_files[] = {"sample_log_small.ulg", "sample_logging_tagged_and_default_params.ulg",
                                  "sample_appended_multiple.ulg"};

// The message of the DataError that parsing `bytes` throws ("" if none).
std::string error_of(const std::string& bytes, const std::string& name = "t.ulg") {
  try {
    (void)resotherm::io::parse_ulog({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, name);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

// A small log: info, a format with an array, two instances, n rows each.
UlogWriter small_log(std::size_t n) {
  UlogWriter w(1000);
  w.info("ver_hw", "RESOTHERM_TEST");
  const std::vector<resotherm::io::UlogFieldSpec> fields = {
      {UlogType::uint64, "timestamp"}, {UlogType::uint32, "device_id"}, {UlogType::float32, "v", 3},
      {UlogType::int16, "count"}};
  const auto a = w.add_topic("probe", fields, 0);
  const auto b = w.add_topic("probe", fields, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 1000.0 * static_cast<double>(i + 1);
    const double ra[] = {t, 7, 0.5 * static_cast<double>(i), -1.25, 3, -static_cast<double>(i)};
    const double rb[] = {t + 1, 8, 1, 2, 3, static_cast<double>(i)};
    w.data(a, ra);
    w.data(b, rb);
  }
  return w;
}

// pyulog's reading of `file`: (topic, instance, field) -> (type, values).
using PyulogTopics = std::map<std::tuple<std::string, unsigned, std::string>, std::pair<std::string, std::vector<double>>>;

// The Python that has numpy (pyulog needs it): Debian's, else the PATH's.
std::string python_with_numpy() {
  for (const char* py : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(py) + " -c 'import numpy' >/dev/null 2>&1").c_str()) == 0) return py;
  return "";
}

bool read_with_pyulog(const std::string& file, PyulogTopics& out, std::string& why) {
  const std::string pyulog = std::string(RESOTHERM_SHARED_DIR) + "/ref/pyulog";
  if (!std::filesystem::exists(pyulog + "/pyulog/core.py")) {
    why = "pyulog not found at " + pyulog;
    return false;
  }
  const std::string py = python_with_numpy();
  if (py.empty()) {
    why = "no python3 with numpy (pyulog needs it)";
    return false;
  }
  const auto dump = scratch_dir() / "pyulog.tsv";
  const std::string cmd = "PYTHONPATH='" + pyulog + "' " + py + " '" + RESOTHERM_SOURCE_DIR +
                          "/tests/io/pyulog/dump_topics.py' '" + file + "' > '" + dump.string() + "'";
  if (std::system(cmd.c_str()) != 0) {
    why = "pyulog failed: " + cmd;
    return false;
  }
  std::istringstream lines(read_file(dump));
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::size_t from = 0;
    for (std::size_t tab; (tab = line.find('\t', from)) != std::string::npos; from = tab + 1)
      cells.push_back(line.substr(from, tab - from));
    cells.push_back(line.substr(from));
    if (cells.size() < 5) continue;
    std::vector<double> values;
    for (std::size_t i = 4; i < cells.size(); ++i) {
      double v = 0;
      std::from_chars(cells[i].data(), cells[i].data() + cells[i].size(), v);
      values.push_back(v);
    }
    out[{cells[0], static_cast<unsigned>(std::stoul(cells[1])), cells[2]}] = {cells[3], std::move(values)};
  }
  return true;
}

TEST(UlogReader, RealFilesReadFieldForFieldAsPyulogReadsThem) {
  for (const char* name : real_files) {
    SCOPED_TRACE(name);
    PyulogTopics expected;
    std::string why;
    if (!read_with_pyulog(real_ulog(name), expected, why)) GTEST_SKIP() << why;
    const UlogLog log = resotherm::io::read_ulog(real_ulog(name));
    std::size_t fields = 0, values = 0, differ = 0;
    for (const auto& t : log.topics)
      for (std::size_t f = 0; f < t.fields.size(); ++f) {
        const auto it = expected.find({t.name, t.multi_id, t.fields[f].name});
        ASSERT_NE(it, expected.end()) << t.name << ":" << int(t.multi_id) << " " << t.fields[f].name << " not in pyulog";
        EXPECT_EQ(it->second.first, resotherm::io::type_name(t.fields[f].type)) << t.fields[f].name;
        ASSERT_EQ(it->second.second.size(), t.row_count()) << t.name << " " << t.fields[f].name;
        for (std::size_t r = 0; r < t.row_count(); ++r) {
          const double got = t.value(f, r), want = it->second.second[r];
          // Bit for bit (NaN equal to NaN: floats the logger wrote as NaN).
          if (!(got == want || (std::isnan(got) && std::isnan(want)))) ++differ;
          ++values;
        }
        ++fields;
      }
    EXPECT_EQ(fields, expected.size()) << "pyulog has fields this reader does not";
    EXPECT_EQ(differ, 0u) << "of " << values << " values";
    EXPECT_GT(values, 10000u);
  }
}

TEST(UlogReader, SensorGyroInstancesFieldsAndConstantDeviceId) {
  const UlogLog log = resotherm::io::read_ulog(real_ulog("sample_log_small.ulg"));
  for (unsigned i = 0; i < 3; ++i) {
    const auto& g = log.topic("sensor_gyro", i);
    EXPECT_EQ(g.row_count(), 6u);
    for (const char* f : {"timestamp", "device_id", "x", "y", "z", "temperature"})
      EXPECT_NE(g.field_index(f), static_cast<std::size_t>(-1)) << f;
  }
  const auto& g0 = log.topic("sensor_gyro", 0);
  EXPECT_EQ(g0.timestamp_us(0), 21312030u);
  const auto constants = resotherm::io::constant_fields(g0);
  const auto id = std::find_if(constants.begin(), constants.end(), [](const auto& c) { return c.first == "device_id"; });
  ASSERT_NE(id, constants.end());
  EXPECT_EQ(id->second, 2424842.0);
  EXPECT_EQ(std::count_if(constants.begin(), constants.end(), [](const auto& c) { return c.first == "x"; }), 0);
  // Arrays as pyulog names them; nested formats as a.b.
  const auto& sc = log.topic("sensor_combined");
  EXPECT_NE(sc.field_index("gyro_rad[2]"), static_cast<std::size_t>(-1));
  const auto& sp = log.topic("position_setpoint_triplet");
  EXPECT_NE(sp.field_index("current.lat"), static_cast<std::size_t>(-1));
  // Info kept, and the tagged log's messages.
  EXPECT_FALSE(log.info.at("ver_hw").empty());
  EXPECT_EQ(log.dropouts.size(), 1u);
  EXPECT_GT(log.syncs, 0u);
  const UlogLog tagged = resotherm::io::read_ulog(real_ulog("sample_logging_tagged_and_default_params.ulg"));
  EXPECT_TRUE(std::any_of(tagged.messages.begin(), tagged.messages.end(), [](const auto& m) { return m.tagged; }));
  const UlogLog appended = resotherm::io::read_ulog(real_ulog("sample_appended_multiple.ulg"));
  EXPECT_EQ(appended.incompat_flags[0] & 1, 1);
  EXPECT_EQ(appended.appended_offsets.size(), 3u);
}

TEST(UlogReader, OptionsSkipInfoMessagesAndOtherTopics) {
  const UlogLog log = resotherm::io::read_ulog(real_ulog("sample_log_small.ulg"),
                                               {.topics = {"sensor_gyro"}, .keep_info = false, .keep_messages = false});
  ASSERT_EQ(log.topics.size(), 3u);
  EXPECT_TRUE(log.info.empty());
  EXPECT_TRUE(log.parameters.empty());
  EXPECT_TRUE(log.messages.empty());
}

TEST(UlogReader, TruncatedAtSeveralOffsetsNamesFileAndByte) {
  const std::string bytes = small_log(3).bytes();
  // The header, inside the flag bits, inside the definitions, a data
  // message cut, one byte short of the end.
  for (std::size_t cut : {std::size_t{10}, std::size_t{30}, std::size_t{70}, bytes.size() - 20, bytes.size() - 1}) {
    SCOPED_TRACE(cut);
    const std::string e = error_of(bytes.substr(0, cut), "cut.ulg");
    EXPECT_EQ(e.rfind("cut.ulg: byte ", 0), 0u) << e;
    EXPECT_TRUE(e.find("truncated") != std::string::npos || e.find("shorter than") != std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos);
  }
  const std::string real = read_file(real_ulog("sample_log_small.ulg"));
  const std::string e = error_of(real.substr(0, real.size() - 1), "small.ulg");
  EXPECT_NE(e.find("small.ulg: byte "), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

TEST(UlogReader, CorruptedBytesAreOneLineErrorsNeverAnotherException) {
  const std::string good = small_log(3).bytes();
  EXPECT_NE(error_of("ULog\x01\x12\x36" + good.substr(7)).find("not a ULog"), std::string::npos);
  std::string zeroed = good;
  const std::size_t last = good.size() - (3 + 2 + 8 + 4 + 12 + 2);  // the last data message's header
  ASSERT_EQ(good[last + 2], 'D');
  std::fill(zeroed.begin() + static_cast<std::ptrdiff_t>(last), zeroed.begin() + static_cast<std::ptrdiff_t>(last) + 3, '\0');
  EXPECT_NE(error_of(zeroed).find("corrupted"), std::string::npos) << error_of(zeroed);
  // Every byte of the first 400 of a real log set to each of a few values:
  // it parses, or fails with a DataError naming the file (the test fails
  // on any other exception).
  const std::string real = read_file(real_ulog("sample_log_small.ulg")).substr(0, 20000);
  std::size_t refused = 0;
  for (std::size_t i = 0; i < 400; ++i)
    for (unsigned char v : {0x00, 0xff, 0x41, 0x7f}) {
      std::string c = real;
      c[i] = static_cast<char>(v);
      const std::string e = error_of(c, "c.ulg");
      if (e.empty()) continue;
      ++refused;
      ASSERT_EQ(e.rfind("c.ulg: ", 0), 0u) << e;
      ASSERT_EQ(e.find('\n'), std::string::npos) << e;
    }
  EXPECT_GT(refused, 100u);
}

TEST(UlogReader, UnknownTopicInstanceAndFieldNameTheFile) {
  const UlogLog log = resotherm::io::read_ulog(real_ulog("sample_log_small.ulg"));
  try {
    (void)log.topic("sensor_gyro", 5);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("topic 'sensor_gyro' has no instance 5 (instances with data: 0, 1, 2)"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("sample_log_small.ulg"), std::string::npos);
  }
  try {
    (void)log.topic("sensor_gyroscope");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no topic 'sensor_gyroscope'"), std::string::npos) << e.what();
  }
  try {
    (void)resotherm::io::topic_columns(log, log.topic("sensor_gyro"), {"timestamp", "rate_dph"});
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("topic 'sensor_gyro' instance 0 has no field 'rate_dph' (fields: timestamp,"),
              std::string::npos)
        << e.what();
  }
}

TEST(UlogReader, NoDataIsRefused) {
  UlogWriter w;
  (void)w.add_topic("probe", {{UlogType::uint64, "timestamp"}, {UlogType::float32, "x"}});
  EXPECT_NE(error_of(w.bytes(), "empty.ulg").find("empty.ulg: no data"), std::string::npos) << error_of(w.bytes());
  EXPECT_NE(error_of(UlogWriter().bytes(), "defs.ulg").find("defs.ulg: no data"), std::string::npos);
  // A data message for a msg_id nobody subscribed.
  std::string bytes = small_log(1).bytes();
  bytes += std::string("\x0a\x00\x44\x09\x00", 5) + std::string(8, '\0');
  EXPECT_NE(error_of(bytes).find("msg_id 9"), std::string::npos) << error_of(bytes);
}

TEST(UlogReader, TopicSpec) {
  std::string name;
  unsigned id = 9;
  EXPECT_TRUE(resotherm::io::parse_topic_spec("sensor_gyro", name, id));
  EXPECT_EQ(name, "sensor_gyro");
  EXPECT_EQ(id, 0u);
  EXPECT_TRUE(resotherm::io::parse_topic_spec("sensor_gyro:2", name, id));
  EXPECT_EQ(id, 2u);
  EXPECT_FALSE(resotherm::io::parse_topic_spec("sensor_gyro:", name, id));
  EXPECT_FALSE(resotherm::io::parse_topic_spec("sensor_gyro:256", name, id));
  EXPECT_FALSE(resotherm::io::parse_topic_spec(":1", name, id));
}

}  // namespace
