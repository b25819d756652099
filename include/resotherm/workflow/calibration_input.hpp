#pragma once
// The log `calibrate` reads, a CSV file (or stdin) or a PX4 ULog's topic,
// with the options a ULog topic gives defaults for: what the command, batch
// and the Python package read.
#include <string>

#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/calibration_log.hpp"
#include "resotherm/workflow/topic_option.hpp"

namespace resotherm::workflow {

// The options of a ULog topic's log: the time column `timestamp`, in µs,
// and PX4's gyro fields' unit (rad/s, px4_rate_unit_of args.rate_col), each
// unless `given` says the user set it.
void apply_ulog_defaults(CalibrateArgs& args, const std::string& topic, const UlogOptionsGiven& given);

// args.input read: with a ULog input (ulog_topic_input: a DataError without
// a topic, RequestError for a topic without a ULog) `topic` read into memory
// (read_ulog_topic) with apply_ulog_defaults on `args`, which calibrate_log
// then takes; else read_calibration_log(args).
CalibrationLog read_calibration_input(CalibrateArgs& args, const std::string& topic, const UlogOptionsGiven& given);

}  // namespace resotherm::workflow
