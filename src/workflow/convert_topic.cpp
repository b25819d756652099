#include "resotherm/workflow/convert_topic.hpp"

#include <fmt/core.h>

#include "resotherm/io/output_file.hpp"
#include "resotherm/io/ulog_reader.hpp"
#include "resotherm/workflow/topic_option.hpp"
#include "topic_csv.hpp"

namespace resotherm::workflow {

std::string convert_topic(const std::string& ulog_path, const std::string& topic_spec, const std::string& out_path) {
  std::string name;
  unsigned instance = 0;
  parse_topic_option(topic_spec, name, instance);
  io::check_output_not_input(out_path, {ulog_path});
  const io::UlogLog log = io::read_ulog(ulog_path, {.topics = {name}, .keep_info = false, .keep_messages = false});
  const io::UlogTopic& t = log.topic(name, instance);
  io::OutputFile out(out_path);
  detail::append_topic_csv_header(out.buffer(), t);
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    detail::append_topic_csv_row(out.buffer(), t, r);
    out.flush_if_large();
  }
  out.commit();
  if (out_path == "-") return {};
  return fmt::format("convert: {} rows of {}:{} ({} fields) -> {}", t.row_count(), name, instance, t.fields.size(), out_path);
}

}  // namespace resotherm::workflow
