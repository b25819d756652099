#pragma once
// A PX4 ULog as the input of the commands that read a CSV log: one topic
// instance (`--topic NAME[:INSTANCE]`) becomes a record in memory
// (log_record.hpp) whose messages name the log, topic and row (calibrate,
// compensate, batch). stability, adev, hat, fit and report take it as a
// private temporary CSV (UlogScratch) whose messages are rewritten to name
// the log and topic. Also `resotherm convert` (one topic as CSV).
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
  // "sensor_gyro"
  const std::string& topic_name() const noexcept { return topic_name_; }
  // `message` with the scratch file named as the log and topic:
  // "SCRATCH:L:C: what" → "log.ulg: topic T:I, row L-1: what", a missing
  // column a missing field.
  std::string shown(std::string_view message) const;

 private:
  std::string dir_, csv_path_, label_, topic_name_;
};

// "radps" when `field` of the PX4 topic `topic` is an angular rate PX4
// logs in rad/s (sensor_gyro x, y, z; sensor_combined gyro_rad[i];
// vehicle_angular_velocity xyz[i]), else "": the unit a ULog input's rate
// column has unless the user says otherwise.
std::string px4_rate_unit(std::string_view topic, std::string_view field);

// "radps" when every column of `rate_cols` (comma-separated; `option`
// names the list in messages) is a PX4 gyro field of the topic of
// `topic_spec` (px4_rate_unit), else "" (also for a spec that is no topic).
std::string px4_rate_unit_of(const std::string& topic_spec, const std::string& rate_cols, const char* option);

// A topic spec checked: NAME or NAME:INSTANCE (0..255); RequestError if not.
void parse_topic_option(const std::string& text, std::string& name, unsigned& instance);

// `resotherm convert`: one topic as CSV, written atomically. Returns the
// line for stderr ("convert: 6 rows of sensor_gyro:0 -> out.csv").
std::string convert_topic(const std::string& ulog_path, const std::string& topic_spec, const std::string& out);

}  // namespace resotherm::workflow
