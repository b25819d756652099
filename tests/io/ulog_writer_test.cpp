#include "resotherm/io/ulog_writer.hpp"

#include <gtest/gtest.h>

#include "resotherm/error.hpp"
#include "resotherm/io/ulog_reader.hpp"

namespace {

using resotherm::io::UlogType;
using resotherm::io::UlogWriter;

resotherm::io::UlogLog parse(const std::string& bytes) {
  return resotherm::io::parse_ulog({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "w.ulg");
}

TEST(UlogWriter, HeaderAndFlagBitsAsTheSpecificationLaysThemOut) {
  const std::string b = UlogWriter(0x0102030405060708ull).bytes();
  ASSERT_EQ(b.size(), 16u + 3u + 40u);
  EXPECT_EQ(b.substr(0, 8), std::string("ULog\x01\x12\x35\x01", 8));
  EXPECT_EQ(b.substr(8, 8), std::string("\x08\x07\x06\x05\x04\x03\x02\x01", 8));  // little endian
  EXPECT_EQ(b.substr(16, 3), std::string("\x28\x00" "B", 3));                     // 40 bytes, 'B'
  EXPECT_EQ(b.substr(19), std::string(40, '\0'));
}

TEST(UlogWriter, RoundTripOfScalarsArraysAndInstances) {
  UlogWriter w(1000);
  w.info("ver_hw", "RESOTHERM_TEST");
  const std::vector<resotherm::io::UlogFieldSpec> fields = {
      {UlogType::uint64, "timestamp"}, {UlogType::uint32, "device_id"}, {UlogType::float32, "v", 3},
      {UlogType::int16, "count"},      {UlogType::float64, "d"}};
  const auto a = w.add_topic("probe", fields, 0);
  const auto b = w.add_topic("probe", fields, 1);
  for (int i = 0; i < 4; ++i) {
    const double ra[] = {1000.0 * (i + 1), 7, 0.5 * i, -1.25, 3, -double(i), 0.1 * i};
    const double rb[] = {1000.0 * (i + 1) + 1, 8, 1, 2, 3, double(i), 1e300};
    w.data(a, ra);
    w.data(b, rb);
  }
  const auto log = parse(w.bytes());
  EXPECT_EQ(log.start_timestamp_us, 1000u);
  EXPECT_EQ(log.info.at("ver_hw"), "RESOTHERM_TEST");
  const auto t = resotherm::io::topic_columns(log, log.topic("probe", 0), {"timestamp", "v[0]", "v[1]", "count", "d"});
  ASSERT_EQ(t.rows(), 4u);
  EXPECT_EQ(t.values[0], (std::vector<double>{1000, 2000, 3000, 4000}));
  EXPECT_EQ(t.values[1], (std::vector<double>{0, 0.5, 1, 1.5}));
  EXPECT_EQ(t.values[2][3], -1.25);
  EXPECT_EQ(t.values[3][3], -3);
  EXPECT_EQ(t.values[4][3], 0.1 * 3);  // a double stays a double
  const auto& p1 = log.topic("probe", 1);
  EXPECT_EQ(p1.value(p1.field_index("device_id"), 2), 8);
  EXPECT_EQ(p1.value(p1.field_index("d"), 0), 1e300);
  EXPECT_EQ(resotherm::io::topic_columns(log, p1).names,
            (std::vector<std::string>{"timestamp", "device_id", "v[0]", "v[1]", "v[2]", "count", "d"}));
}

// The message types in the order written, after the header and flag bits.
std::string message_types(const std::string& bytes) {
  std::string kinds;
  for (std::size_t at = 16; at + 3 <= bytes.size();) {
    const std::size_t size = static_cast<unsigned char>(bytes[at]) | static_cast<unsigned char>(bytes[at + 1]) << 8;
    kinds += bytes[at + 2];
    at += 3 + size;
  }
  return kinds;
}

TEST(UlogWriter, EveryFormatComesBeforeTheFirstSubscription) {
  // The definitions section (B, I, F) whole, then the data section (A, D,
  // L): pyulog stops reading formats at the first subscription.
  UlogWriter w;
  w.info("ver_hw", "RESOTHERM_TEST");
  const auto a = w.add_topic("sensor_gyro", {{UlogType::uint64, "timestamp"}, {UlogType::float32, "x"}});
  const auto b = w.add_topic("truth", {{UlogType::uint64, "timestamp"}, {UlogType::float64, "y"}});
  const double ra[] = {1, 0.5}, rb[] = {1, 0.25};
  w.data(a, ra);
  w.data(b, rb);
  // Another instance of a known format is a subscription in the data section.
  const auto c = w.add_topic("sensor_gyro", {{UlogType::uint64, "timestamp"}, {UlogType::float32, "x"}}, 1);
  w.data(c, ra);
  w.log_message('6', 2, "done");
  EXPECT_EQ(message_types(w.bytes()), "BIFFAADDADL");
  const auto log = parse(w.bytes());
  EXPECT_EQ(log.topic("truth", 0).value(1, 0), 0.25);
  EXPECT_EQ(log.topic("sensor_gyro", 1).value(1, 0), 0.5);
  // A new format once the data has begun would belong to the definitions.
  EXPECT_THROW((void)w.add_topic("late", {{UlogType::uint64, "timestamp"}}), resotherm::RequestError);
  // Subscriptions without data are written too.
  UlogWriter empty;
  (void)empty.add_topic("t", {{UlogType::uint64, "timestamp"}});
  EXPECT_EQ(message_types(empty.take_bytes()), "BFA");
}

TEST(UlogWriter, RefusesWhatItCannotWrite) {
  UlogWriter w;
  EXPECT_THROW((void)w.add_topic("t", {{UlogType::float32, "x"}}), resotherm::RequestError);  // no timestamp first
  const auto id = w.add_topic("t", {{UlogType::uint64, "timestamp"}, {UlogType::uint8, "n"}});
  const double too_big[] = {1, 256}, negative[] = {-1, 1}, few[] = {1};
  EXPECT_THROW(w.data(id, too_big), resotherm::DataError);
  EXPECT_THROW(w.data(id, negative), resotherm::DataError);
  EXPECT_THROW(w.data(id, few), resotherm::RequestError);
  EXPECT_THROW(w.info("late", "x"), resotherm::RequestError);  // info belongs before the subscriptions
}

}  // namespace
