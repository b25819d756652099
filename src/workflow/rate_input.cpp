#include "resotherm/workflow/rate_input.hpp"

#include "resotherm/workflow/log_record.hpp"
#include "resotherm/workflow/px4_rate_units.hpp"
#include "resotherm/workflow/topic_option.hpp"
#include "resotherm/workflow/ulog_topic.hpp"

namespace resotherm::workflow {

std::vector<RateRecord> read_rate_input(const RateSource& given, const std::vector<std::string>& columns) {
  if (!ulog_topic_input(given.input, given.topic)) return read_rate_records(given, columns);
  RateSource source = given;
  if (!source.time_col && !source.rate_hz) source.time_col = "timestamp";
  const LogRecord log = read_ulog_topic(source.input, source.topic, source.time_col.value_or(""));
  // Every column read (adev's and hat's several, not source.column alone).
  if (!source.unit)
    if (const core::RateUnit u = px4_rate_unit_of(source.topic, columns); u != core::RateUnit::unknown)
      source.unit = model::RateUnitLabel{u, {}};
  return rate_records(log, source, columns);
}

}  // namespace resotherm::workflow
