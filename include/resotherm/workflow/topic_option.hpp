#pragma once
// `--topic NAME[:INSTANCE]`, the option that picks a ULog's topic instance:
// the spec checked, whether an input is a ULog to read with it, and what a
// ULog read without one is told.
#include <string>
#include <string_view>
#include <vector>

namespace resotherm::workflow {

// A topic spec checked: NAME or NAME:INSTANCE (0..255); RequestError if not.
void parse_topic_option(const std::string& text, std::string& name, unsigned& instance);

// True when `input` is a ULog (ulog_topic.hpp: is_ulog_input), to be read
// with `topic`, false for a CSV. A DataError for a ULog without a topic
// (topic_needed(input, "--topic NAME[:INSTANCE]")), RequestError for a
// topic without a ULog.
bool ulog_topic_input(const std::string& input, const std::string& topic);

// The same for a command of several inputs ("": not given; report's
// --chamber and --run): which are ULogs, read with `topic`. A DataError for
// a ULog when there is no topic (the first's topic_needed), RequestError
// `no_ulog` for a topic when none is a ULog.
std::vector<bool> ulog_topic_inputs(const std::vector<std::string>& inputs, const std::string& topic,
                                    const std::string& no_ulog);

// What a ULog read without a topic is told: "log.ulg is a ULog: give GIVE
// (the topics: resotherm inspect log.ulg)", `give` the caller's spelling of
// the option ("--topic NAME[:INSTANCE]", "topic='NAME[:INSTANCE]'").
std::string topic_needed(const std::string& path, std::string_view give);

// Which of the options a ULog topic gives a default for the user set
// (calibrate, compensate: --time-col, --time-unit, --rate-unit); an option
// not set takes the ULog's (`timestamp`, µs, PX4's rad/s).
struct UlogOptionsGiven {
  bool time_col = false;
  bool time_unit = false;
  bool rate_unit = false;
};

}  // namespace resotherm::workflow
