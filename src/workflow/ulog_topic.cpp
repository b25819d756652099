#include "resotherm/workflow/ulog_topic.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <system_error>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/ulog_reader.hpp"
#include "resotherm/workflow/topic_option.hpp"
#include "topic_csv.hpp"

namespace resotherm::workflow {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t none = static_cast<std::size_t>(-1);

bool is_integer(io::UlogType t) { return t != io::UlogType::float32 && t != io::UlogType::float64; }

}  // namespace

bool is_ulog_input(const std::string& path) {
  if (path == "-") return false;
  // Only a regular file is looked into: a FIFO's bytes, once read, are gone.
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && io::is_ulog_file(path)) return true;
  const std::string ext = fs::path(path).extension().string();
  return ext == ".ulg" || ext == ".ULG";
}

namespace {

// The topic instance of `topic_spec`, read (only its data), and the index
// of `seconds_field` (none when empty): a DataError naming the log for a
// bad file, an unknown topic or instance, or a field it does not have.
struct TopicRead {
  TopicRead() = default;
  TopicRead(TopicRead&&) = default;  // a moved vector keeps its elements: `topic` stays valid
  TopicRead(const TopicRead&) = delete;
  io::UlogLog log;
  const io::UlogTopic* topic = nullptr;  // in log.topics
  std::size_t seconds = none;
  std::string name, label;
  unsigned instance = 0;
};

TopicRead read_topic(const std::string& ulog_path, const std::string& topic_spec, const std::string& seconds_field) {
  TopicRead r;
  parse_topic_option(topic_spec, r.name, r.instance);
  r.label = fmt::format("{}: topic {}:{}", io::shown_path(ulog_path), r.name, r.instance);
  r.log = io::read_ulog(ulog_path, {.topics = {r.name}, .keep_info = false, .keep_messages = false});
  r.topic = &r.log.topic(r.name, r.instance);
  const io::UlogTopic& t = *r.topic;
  if (!seconds_field.empty()) {
    r.seconds = t.field_index(seconds_field);
    if (r.seconds == none) {
      (void)io::topic_columns(r.log, t, {seconds_field});  // throws, listing the fields
      throw io::DataError(fmt::format("{}: no field '{}'", r.label, seconds_field));
    }
    if (!is_integer(t.fields[r.seconds].type))
      throw io::DataError(fmt::format("{}: field '{}' is a {}, not a PX4 time in µs", r.label, seconds_field,
                                      io::type_name(t.fields[r.seconds].type)));
  }
  return r;
}

std::vector<std::pair<std::string, std::string>> topic_notes(const std::string& topic,
                                                             const std::vector<std::pair<std::string, double>>& constants) {
  std::vector<std::pair<std::string, std::string>> notes = {{"ulog_topic", topic}};
  for (const auto& [name, value] : constants)
    if (name == "device_id") notes.emplace_back("ulog_device_id", io::format_number(value));
  return notes;
}

// A field's value as its CSV text reads back: a float through its shortest
// text (what ulog2csv and `convert` write), the others exactly.
std::vector<double> field_values(const io::UlogTopic& t, std::size_t field, bool seconds) {
  std::vector<double> v(t.row_count());
  const io::UlogType type = t.fields[field].type;
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (seconds) {
      v[r] = t.value(field, r) / 1e6;  // µs → s, correctly rounded
    } else if (type == io::UlogType::float32) {
      char text[32];
      const auto end = std::to_chars(text, text + sizeof text, static_cast<float>(t.value(field, r))).ptr;
      v[r] = std::isfinite(t.value(field, r)) ? io::parse_number(std::string_view(text, end - text)).value
                                              : t.value(field, r);
    } else {
      v[r] = t.value(field, r);
    }
  }
  return v;
}

}  // namespace

LogRecord read_ulog_topic(const std::string& ulog_path, const std::string& topic_spec, const std::string& seconds_field) {
  const auto read = std::make_shared<const TopicRead>(read_topic(ulog_path, topic_spec, seconds_field));
  const TopicRead& r = *read;
  const io::UlogTopic& t = *r.topic;
  if (t.row_count() == 0) throw io::DataError(fmt::format("{}: no data rows", r.label));
  LogRecord record;
  record.source = r.label;
  record.file = ulog_path;
  record.column_word = "field";
  record.first_row = 1;
  for (std::size_t f = 0; f < t.fields.size(); ++f) {
    record.names.push_back(t.fields[f].name);
    record.values.push_back(field_values(t, f, f == r.seconds));
  }
  record.notes = topic_notes(fmt::format("{}:{}", r.name, r.instance), io::constant_fields(t));
  record.row_text = [read](std::string& out, std::size_t row) {
    detail::append_topic_csv_row(out, *read->topic, row, read->seconds);
    out.pop_back();  // the line end
  };
  return record;
}
}  // namespace resotherm::workflow
