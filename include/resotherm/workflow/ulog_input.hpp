#pragma once
// A PX4 ULog as the input of the commands that read a CSV log: one topic
// instance (`--topic NAME[:INSTANCE]`) becomes a record in memory
// (log_record.hpp) whose messages name the log, topic and row. The commands
// not yet reading records take it as a private temporary CSV (UlogScratch)
// whose messages are rewritten to name the log and topic. Also `resotherm
// convert` (one topic as CSV).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "resotherm/io/ulog_reader.hpp"
#include "resotherm/workflow/log_record.hpp"

namespace resotherm::workflow {

// True when `path` is a ULog: a regular file with its magic bytes, or a
// name ending in .ulg (a file that cannot be read: the reader says why). A
// FIFO or stdin is never read here (its bytes would be lost to the command).
bool is_ulog_input(const std::string& path);

// The topic as CSV text appended to `out`: its fields as pyulog names them
// (the header), one row per data message; integer fields as integers
// (exact, 64-bit included), float and double fields in the shortest text
// that reads back to the same float or double (as ulog2csv writes them).
// `seconds_field`, if not empty, is written in s instead of µs (a PX4
// time field such as timestamp, for the commands that take time in s).
void append_topic_csv_header(std::string& out, const io::UlogTopic& topic);
void append_topic_csv_row(std::string& out, const io::UlogTopic& topic, std::size_t row,
                          std::size_t seconds_field = static_cast<std::size_t>(-1));

// One topic instance of a ULog as a record: its fields as pyulog names them
// (the columns, "field" in messages), one row per data message, each value
// as the topic's CSV (`convert`, ulog2csv) reads back: a float field through
// its shortest text, integers exact; `seconds_field`, if not empty, in s
// instead of µs. Its notes: ("ulog_topic", "sensor_gyro:0") and
// ("ulog_device_id", "2424842") when the topic has a constant device_id.
// A DataError naming the log for a bad file, an unknown topic or instance,
// a topic without data, or a `seconds_field` the topic does not have.
LogRecord read_ulog_topic(const std::string& ulog_path, const std::string& topic_spec,
                          const std::string& seconds_field = "");

// One topic of a ULog as a private CSV, removed with this object.
class UlogScratch {
 public:
  // Reads the log (only that topic's data) and writes the CSV. A DataError
  // naming the log for a bad file, an unknown topic or instance, a topic
  // without data, or a `seconds_field` the topic does not have.
  UlogScratch(const std::string& ulog_path, const std::string& topic_spec, const std::string& seconds_field = "");
  ~UlogScratch();
  UlogScratch(const UlogScratch&) = delete;
  UlogScratch& operator=(const UlogScratch&) = delete;

  const std::string& csv_path() const noexcept { return csv_path_; }
  // "log.ulg: topic sensor_gyro:0"
  const std::string& label() const noexcept { return label_; }
  const std::string& ulog_path() const noexcept { return ulog_path_; }
  // "sensor_gyro:0", and "sensor_gyro"
  std::string topic() const;
  const std::string& topic_name() const noexcept { return topic_name_; }
  // The topic's fields that never change, with their value (device_id).
  const std::vector<std::pair<std::string, double>>& constants() const noexcept { return constants_; }
  // What a calibration's provenance records of the topic: ("ulog_topic",
  // "sensor_gyro:0") and ("ulog_device_id", "2424842") when it has one.
  std::vector<std::pair<std::string, std::string>> provenance_notes() const;
  // `message` with the scratch file named as the log and topic:
  // "SCRATCH:L:C: what" → "log.ulg: topic T:I, row L-1: what", a missing
  // column a missing field.
  std::string shown(std::string_view message) const;

 private:
  std::string ulog_path_, dir_, csv_path_, label_, topic_name_;
  unsigned instance_ = 0;
  std::vector<std::pair<std::string, double>> constants_;
};

// "radps" when `field` of the PX4 topic `topic` is an angular rate PX4
// logs in rad/s (sensor_gyro x, y, z; sensor_combined gyro_rad[i];
// vehicle_angular_velocity xyz[i]), else "": the unit a ULog input's rate
// column has unless the user says otherwise.
std::string px4_rate_unit(std::string_view topic, std::string_view field);

// A topic spec checked: NAME or NAME:INSTANCE (0..255); RequestError if not.
void parse_topic_option(const std::string& text, std::string& name, unsigned& instance);

// `resotherm convert`: one topic as CSV, written atomically. Returns the
// line for stderr ("convert: 6 rows of sensor_gyro:0 -> out.csv").
std::string convert_topic(const std::string& ulog_path, const std::string& topic_spec, const std::string& out);

}  // namespace resotherm::workflow
