#include "ulog_option.hpp"

#include "resotherm/workflow/column_names.hpp"

namespace resotherm::app {

CLI::Option* add_topic_option(CLI::App& sub, std::string& topic) {
  return sub.add_option("--topic", topic,
                        "With a PX4 ULog as --input (FILE.ulg): the topic to read, NAME or NAME:INSTANCE (instance 0 "
                        "by default); its fields are the columns (pyulog's names: x, temperature, gyro_rad[0]) and "
                        "`timestamp` (µs) the time column (see `resotherm inspect FILE.ulg`)");
}

bool ulog_input(const std::string& input, const std::string& topic) {
  if (!workflow::is_ulog_input(input)) {
    if (!topic.empty()) throw UsageError("--topic is for a ULog input (FILE.ulg); " + io::shown_path(input) + " is not one");
    return false;
  }
  // A DataError (exit 1): the input, a ULog, is no table without a topic.
  if (topic.empty())
    throw io::DataError(io::shown_path(input) + " is a ULog: give --topic NAME[:INSTANCE] (the topics: resotherm inspect " +
                     io::shown_path(input) + ")");
  return true;
}

std::unique_ptr<workflow::UlogScratch> open_ulog_input(const std::string& input, const std::string& topic,
                                                       const std::string& seconds_field) {
  if (!ulog_input(input, topic)) return nullptr;
  return std::make_unique<workflow::UlogScratch>(input, topic, seconds_field);
}

std::unique_ptr<workflow::UlogScratch> open_rate_source(workflow::RateSource& source, const std::string& topic) {
  if (!workflow::is_ulog_input(source.input)) return open_ulog_input(source.input, topic);
  if (!source.time_col && !source.rate_hz) source.time_col = "timestamp";
  auto scratch = open_ulog_input(source.input, topic, source.time_col.value_or(""));
  if (!source.unit)
    if (std::string u = workflow::px4_rate_unit(scratch->topic_name(), source.column); !u.empty()) source.unit = u;
  source.input = scratch->csv_path();
  return scratch;
}

std::string shown(std::initializer_list<const workflow::UlogScratch*> scratches, std::string text) {
  for (const workflow::UlogScratch* s : scratches)
    if (s) text = s->shown(text);
  return text;
}

}  // namespace resotherm::app
