#include "resotherm/workflow/ulog_topic.hpp"

#include <gtest/gtest.h>


#include "resotherm/io/data_error.hpp"
#include "resotherm/io/ulog_writer.hpp"
#include "resotherm/workflow/rate_input.hpp"
#include "resotherm/workflow/rate_record.hpp"
#include "support/cli.hpp"
#include "support/error_message.hpp"
#include "workflow/support/extremes_log.hpp"

namespace {

using resotherm::io::UlogType;
using resotherm::test::extremes_log;
using resotherm::test::error_of;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

// A topic whose time goes back at row 3 (1-based) and whose x is constant.
std::string backwards_log() {
  resotherm::io::UlogWriter w;
  const auto id = w.add_topic("probe", {{UlogType::uint64, "timestamp"}, {UlogType::float32, "x"}});
  for (double t_us : {1000000.0, 1100000.0, 1050000.0, 1200000.0}) {
    const double row[] = {t_us, 0.5};
    w.data(id, row);
  }
  return w.bytes();
}

TEST(UlogTopic, BadTopicsAndTimeFieldsNameTheLog) {
  const auto dir = scratch_dir();
  write_file(dir / "x.ulg", extremes_log());
  const std::string log = (dir / "x.ulg").string();
  auto error = [&](const std::string& topic, const std::string& seconds) {
    return error_of([&] { (void)resotherm::workflow::read_ulog_topic(log, topic, seconds); });
  };
  EXPECT_EQ(error("probe:1", ""), log + ": topic 'probe' has no instance 1 (instances with data: 0)");
  EXPECT_EQ(error("probe", "x"), log + ": topic probe:0: field 'x' is a float, not a PX4 time in µs");
  EXPECT_NE(error("probe", "t"), "");
  EXPECT_NE(error("probe:", "").find("--topic 'probe:': expected NAME or NAME:INSTANCE"), std::string::npos);
}

TEST(UlogTopic, RateRecordsOfATopicNameItsRowsAndFields) {
  const auto dir = scratch_dir();
  write_file(dir / "b.ulg", backwards_log());
  const std::string log = (dir / "b.ulg").string();
  using resotherm::workflow::RateSource;
  const resotherm::workflow::LogRecord r = resotherm::workflow::read_ulog_topic(log, "probe", "timestamp");
  RateSource timed;
  timed.time_col = "timestamp";
  EXPECT_EQ(error_of([&] { (void)resotherm::workflow::rate_records(r, timed, {"x"}); }),
            log + ": topic probe:0, row 3: column 'timestamp': time does not increase (step -0.050000000000000044 s "
                  "after the previous row)");
  EXPECT_EQ(error_of([&] { (void)resotherm::workflow::rate_records(r, timed, {"q"}); }),
            log + ": topic probe:0: no field 'q' (fields: timestamp, x)");
  RateSource at_rate;
  at_rate.rate_hz = 10.0;
  const auto records = resotherm::workflow::rate_records(r, at_rate, {"x"});
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].path, log + ": topic probe:0");
  EXPECT_EQ(records[0].y, (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(error_of([&] { resotherm::workflow::require_varying(records[0]); }),
            log + ": topic probe:0: column 'x': every sample is 0.5: a constant record has no deviation, noise type or "
                  "confidence interval to give");
  // The command's way in: PX4's defaults (time column `timestamp`, in s).
  RateSource source;
  source.input = log;
  source.topic = "probe";
  source.column = "x";
  EXPECT_EQ(error_of([&] { (void)resotherm::workflow::read_rate_input(source, {"x"}); }),
            error_of([&] { (void)resotherm::workflow::rate_records(r, timed, {"x"}); }));
}

TEST(UlogTopic, TopicRecordHoldsWhatItsCsvReadsBack) {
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

}  // namespace
