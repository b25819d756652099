#pragma once
// A minimal ULog writer (PX4's "ULog File Format", version 1): the header,
// the flag bits (no appended data), info strings such as `ver_hw`, one
// format per topic of scalar and array fields, its add_logged subscription
// and data messages. The definitions section (flag bits, info, formats)
// comes whole before the data section (subscriptions, data, logged
// strings), as the format lays out and pyulog needs. What the simulator
// writes and the tests build logs with; io::read_ulog reads it back. Bytes
// go to a buffer; write the file with io::write_text_file (atomic).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "resotherm/io/ulog_reader.hpp"

namespace resotherm::io {

// A field of a topic to write: a scalar (array_size 0) or an array.
struct UlogFieldSpec {
  UlogType type{};
  std::string name;
  std::size_t array_size = 0;
};

class UlogWriter {
 public:
  explicit UlogWriter(std::uint64_t start_timestamp_us = 0);

  // An 'I' message with a char[N] value (before the first topic).
  void info(std::string_view key, std::string_view value);
  // A format and its subscription ('F' and 'A'); returns the msg_id.
  // The first field must be `uint64_t timestamp`, as PX4's are. Formats of
  // one name share the first definition (several instances). A new format
  // once the data has begun is a RequestError (another instance is not).
  std::uint16_t add_topic(std::string_view name, const std::vector<UlogFieldSpec>& fields, std::uint8_t multi_id = 0);
  // A data message: one value per scalar (array elements in order), each
  // converted to the field's type (integers rounded toward zero; one outside
  // the integer type's range is a DataError; a count of values that is not
  // the topic's fields a RequestError).
  void data(std::uint16_t msg_id, std::span<const double> values);
  // A logged string ('L'): level '0'..'7'.
  void log_message(char level, std::uint64_t timestamp_us, std::string_view text);

  // The bytes so far (they close the definitions: no new format after).
  const std::string& bytes() {
    start_data();
    return out_;
  }
  // The bytes so far, handed over and cleared (to stream a long log).
  std::string take_bytes() {
    start_data();
    return std::exchange(out_, {});
  }

 private:
  void message(char type, std::string_view body);
  static void append_message(std::string& out, char type, std::string_view body);
  // The held-back subscriptions written: the data section begins.
  void start_data();
  struct Topic {
    std::vector<UlogType> scalars;
  };
  std::string out_;
  std::vector<std::string> formats_;
  std::vector<Topic> topics_;  // by msg_id
  std::string subscriptions_;  // 'A' messages not yet written (before the data)
  bool data_started_ = false;
};

}  // namespace resotherm::io
