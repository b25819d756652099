#pragma once
// One topic instance of a PX4 ULog (`--topic NAME[:INSTANCE]`) as a record
// in memory (log_record.hpp) whose messages name the log, topic and row:
// what calibrate, compensate, batch, stability, adev, hat, fit and report
// read from a ULog.
#include <string>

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

}  // namespace resotherm::workflow
