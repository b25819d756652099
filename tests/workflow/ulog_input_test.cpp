#include "resotherm/workflow/ulog_input.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/ulog_writer.hpp"
#include "support/cli.hpp"

namespace {

using resotherm::io::UlogType;
using resotherm::test::read_file;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;
using resotherm::workflow::UlogScratch;
namespace fs = std::filesystem;

// A log of every integer type at its extremes (beyond double's 2^53 for 64 bits).
std::string extremes_log() {
  resotherm::io::UlogWriter w;
  const auto id = w.add_topic("probe", {{UlogType::uint64, "timestamp"}, {UlogType::int16, "i16"},
                                        {UlogType::int64, "i64"}, {UlogType::uint32, "device_id"},
                                        {UlogType::float32, "x"}});
  const double a[] = {1000000, -32768, -9.2233720368547758e18, 4294967295.0, 0.1};
  const double b[] = {1200000, 32767, 9007199254740993.0 /* 2^53 + 1: a double holds 2^53 */, 4294967295.0, -2.5};
  w.data(id, a);
  w.data(id, b);
  return w.bytes();
}

TEST(UlogInput, ScratchCsvHoldsExactIntegersAndIsRemoved) {
  const auto dir = scratch_dir();
  write_file(dir / "x.ulg", extremes_log());
  std::string scratch_path;
  {
    const UlogScratch s((dir / "x.ulg").string(), "probe", "timestamp");
    scratch_path = s.csv_path();
    EXPECT_EQ(read_file(scratch_path),
              "timestamp,i16,i64,device_id,x\n"
              "1,-32768,-9223372036854775808,4294967295,0.1\n"
              "1.2,32767,9007199254740992,4294967295,-2.5\n");
  }
  EXPECT_FALSE(fs::exists(scratch_path));
  EXPECT_FALSE(fs::exists(fs::path(scratch_path).parent_path()));
}

TEST(UlogInput, MessagesNameTheLogTopicAndRowNotTheScratchFile) {
  const auto dir = scratch_dir();
  write_file(dir / "x.ulg", extremes_log());
  const UlogScratch s((dir / "x.ulg").string(), "probe:0");
  const std::string p = s.csv_path(), log = (dir / "x.ulg").string();
  EXPECT_EQ(s.shown(p + ":3:5: column 'x': too large"), log + ": topic probe:0, row 2: column 'x': too large");
  EXPECT_EQ(s.shown(p + ":7: time does not increase"), log + ": topic probe:0, row 6: time does not increase");
  EXPECT_EQ(s.shown("in " + p + ": no column 'q' (columns: a, b)"),
            "in " + log + ": topic probe:0: no field 'q' (fields: a, b)");
}

TEST(UlogInput, BadTopicsAndTimeFieldsNameTheLog) {
  const auto dir = scratch_dir();
  write_file(dir / "x.ulg", extremes_log());
  const std::string log = (dir / "x.ulg").string();
  auto error = [&](const std::string& topic, const std::string& seconds) {
    try {
      UlogScratch s(log, topic, seconds);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("probe:1", ""), log + ": topic 'probe' has no instance 1 (instances with data: 0)");
  EXPECT_EQ(error("probe", "x"), log + ": topic probe:0: field 'x' is a float, not a PX4 time in µs");
  EXPECT_NE(error("probe", "t"), "");
  EXPECT_NE(error("probe:", "").find("--topic 'probe:': expected NAME or NAME:INSTANCE"), std::string::npos);
}

TEST(UlogInput, Px4RateUnits) {
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("sensor_gyro", "z"), "radps");
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("sensor_combined", "gyro_rad[1]"), "radps");
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("sensor_gyro", "temperature"), "");
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("resotherm_sim", "x"), "");
}

}  // namespace

TEST(UlogInput, TopicRecordHoldsWhatItsCsvReadsBack) {
  const auto dir = scratch_dir();
  write_file(dir / "x.ulg", extremes_log());
  const std::string log = (dir / "x.ulg").string();
  const resotherm::workflow::LogRecord r = resotherm::workflow::read_ulog_topic(log, "probe", "timestamp");
  EXPECT_EQ(r.source, log + ": topic probe:0");
  EXPECT_EQ(r.file, log);
  EXPECT_EQ(r.names, (std::vector<std::string>{"timestamp", "i16", "i64", "device_id", "x"}));
  ASSERT_EQ(r.rows(), 2u);
  EXPECT_EQ(r.values[0], (std::vector<double>{1.0, 1.2}));  // µs → s
  EXPECT_EQ(r.values[2][0], -9.2233720368547758e18);
  // A float as its shortest text reads back (0.1, not 0.100000001490116...), as `convert` writes it.
  EXPECT_EQ(r.values[4][0], 0.1);
  EXPECT_EQ(r.values[4][1], -2.5);
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_EQ(r.notes[1], (std::pair<std::string, std::string>{"ulog_device_id", "4294967295"}));
  std::string row;
  r.row_text(row, 1);
  EXPECT_EQ(row, "1.2,32767,9007199254740992,4294967295,-2.5");
  try {
    (void)r.index("q");
    ADD_FAILURE() << "no field 'q'";
  } catch (const resotherm::io::DataError& e) {
    EXPECT_EQ(std::string(e.what()), log + ": topic probe:0: no field 'q' (fields: timestamp, i16, i64, device_id, x)");
  }
}
