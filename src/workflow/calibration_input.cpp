#include "resotherm/workflow/calibration_input.hpp"

#include "resotherm/workflow/log_record.hpp"
#include "resotherm/workflow/px4_rate_units.hpp"
#include "resotherm/workflow/ulog_topic.hpp"

namespace resotherm::workflow {

void apply_ulog_defaults(CalibrateArgs& args, const std::string& topic, const UlogOptionsGiven& given) {
  if (!given.time_col) args.time_col = "timestamp";
  if (!given.time_unit) args.time_unit = "us";
  if (!given.rate_unit)
    if (const core::RateUnit u = px4_rate_unit_of(topic, args.rate_col, "--rate-col"); u != core::RateUnit::unknown)
      args.rate_unit = u;
}

CalibrationLog read_calibration_input(CalibrateArgs& args, const std::string& topic, const UlogOptionsGiven& given) {
  if (!ulog_topic_input(args.input, topic)) return read_calibration_log(args);
  const LogRecord record = read_ulog_topic(args.input, topic);
  apply_ulog_defaults(args, topic, given);
  return calibration_log(record, args);
}

}  // namespace resotherm::workflow
