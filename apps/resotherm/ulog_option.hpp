#pragma once
// `--topic NAME[:INSTANCE]` on every command that reads a log: when its
// --input is a PX4 ULog, that topic instance is read into memory
// (workflow::read_ulog_topic: calibrate, compensate) or converted to a
// private CSV (workflow::UlogScratch) which the command reads, every message
// that would name the private file naming the log and topic instead.
#include <CLI/CLI.hpp>

#include <initializer_list>
#include <memory>
#include <string>

#include "command.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/workflow/rate_record.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/ulog_input.hpp"

namespace resotherm::app {

CLI::Option* add_topic_option(CLI::App& sub, std::string& topic);

// True when `input` is a ULog (read it with workflow::read_ulog_topic), false
// for a CSV. A DataError for a ULog without --topic, UsageError for --topic
// without a ULog.
bool ulog_input(const std::string& input, const std::string& topic);

// The topic of `input` as a scratch CSV (stability, adev, hat, fit and
// report read files), or null when `input` is not a
// ULog. A DataError for a ULog without --topic, UsageError for --topic
// without a ULog.
// `seconds_field`: that field (a PX4 time in µs) is handed over in s.
std::unique_ptr<workflow::UlogScratch> open_ulog_input(const std::string& input, const std::string& topic,
                                                       const std::string& seconds_field = "");

// For adev, stability and hat (time in s): the source's input replaced by
// the topic's CSV when it is a ULog; its time column `timestamp` unless
// --time-col or --rate-hz is given, handed over in s; the unit rad/s for
// a PX4 gyro field (workflow::px4_rate_unit) unless --unit is given.
std::unique_ptr<workflow::UlogScratch> open_rate_source(workflow::RateSource& source, const std::string& topic);

// `text` with every scratch file named as its log and topic.
std::string shown(std::initializer_list<const workflow::UlogScratch*> scratches, std::string text);

// Runs job(); what escapes it is rethrown as the same kind of error with
// the scratch files named as their logs and topics.
template <typename Job>
auto rewriting_errors(std::initializer_list<const workflow::UlogScratch*> scratches, Job job) -> decltype(job()) {
  try {
    return job();
  } catch (const workflow::UnknownSampleInterval& e) {
    throw workflow::UnknownSampleInterval(shown(scratches, e.what()));
  } catch (const RequestError& e) {
    throw RequestError(shown(scratches, e.what()));
  } catch (const DataError& e) {
    throw DataError(shown(scratches, e.what()));
  } catch (const std::exception& e) {
    throw Error(shown(scratches, e.what()));
  }
}

}  // namespace resotherm::app
