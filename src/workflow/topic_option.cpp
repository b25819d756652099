#include "resotherm/workflow/topic_option.hpp"

#include <fmt/core.h>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/ulog_reader.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/ulog_topic.hpp"

namespace resotherm::workflow {

void parse_topic_option(const std::string& text, std::string& name, unsigned& instance) {
  if (!io::parse_topic_spec(text, name, instance))
    throw RequestError(fmt::format("--topic '{}': expected NAME or NAME:INSTANCE (instance 0..255)", io::printable(text)));
}

bool ulog_topic_input(const std::string& input, const std::string& topic) {
  return ulog_topic_inputs(
      {input}, topic, fmt::format("--topic is for a ULog input (FILE.ulg); {} is not one", io::shown_path(input)))[0];
}

std::vector<bool> ulog_topic_inputs(const std::vector<std::string>& inputs, const std::string& topic,
                                    const std::string& no_ulog) {
  std::vector<bool> ulog;
  const std::string* first = nullptr;
  for (const std::string& input : inputs) {
    ulog.push_back(!input.empty() && is_ulog_input(input));
    if (ulog.back() && !first) first = &input;
  }
  if (!first) {
    if (!topic.empty()) throw RequestError(no_ulog);
    return ulog;
  }
  // A DataError (exit 1): the input, a ULog, is no table without a topic.
  if (topic.empty()) throw io::DataError(topic_needed(*first, "--topic NAME[:INSTANCE]"));
  return ulog;
}

std::string topic_needed(const std::string& path, std::string_view give) {
  return fmt::format("{} is a ULog: give {} (the topics: resotherm inspect {})", io::shown_path(path), give,
                     io::shown_path(path));
}

}  // namespace resotherm::workflow
