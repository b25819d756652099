#pragma once
// The rate records a command reads from --input: a CSV file, or a PX4
// ULog's topic read into memory, with the ULog's defaults (the time column
// `timestamp`, PX4's rad/s).
#include <string>
#include <vector>

#include "resotherm/workflow/rate_record.hpp"

namespace resotherm::workflow {

// What stability, adev, hat and noise read: read_rate_records of a CSV file, or
// with a ULog input (source.topic, topic_option.hpp: ulog_topic_input) that
// topic read into memory (read_ulog_topic), its time column `timestamp`
// unless source.time_col or rate_hz says otherwise (the time column, PX4's
// µs, read in s), the unit rad/s when every column is a PX4 gyro field
// (px4_rate_unit_of `columns`) unless source.unit says otherwise.
std::vector<RateRecord> read_rate_input(const RateSource& source, const std::vector<std::string>& columns);

}  // namespace resotherm::workflow
