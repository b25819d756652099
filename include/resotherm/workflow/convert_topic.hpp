#pragma once
// `resotherm convert`: one topic instance of a PX4 ULog as CSV, as pyulog's
// ulog2csv writes it.
#include <string>

namespace resotherm::workflow {

// The topic as CSV, written atomically: its fields as pyulog names them
// (the header), integers exact, floats in their shortest text. Returns the
// line for stderr ("convert: 6 rows of sensor_gyro:0 (8 fields) ->
// out.csv"; empty for stdout).
std::string convert_topic(const std::string& ulog_path, const std::string& topic_spec, const std::string& out);

}  // namespace resotherm::workflow
