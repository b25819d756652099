#include "resotherm/workflow/ulog_input.hpp"

#include <fmt/core.h>
#include <stdlib.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <system_error>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t none = static_cast<std::size_t>(-1);

bool is_integer(io::UlogType t) { return t != io::UlogType::float32 && t != io::UlogType::float64; }
bool is_signed(io::UlogType t) {
  using io::UlogType;
  return t == UlogType::int8 || t == UlogType::int16 || t == UlogType::int32 || t == UlogType::int64 ||
         t == UlogType::boolean || t == UlogType::character;  // bool and char: pyulog's int8
}

// A field's value exactly as text: integers in full, floats shortest.
void append_field(std::string& out, const io::UlogTopic& t, std::size_t field, std::size_t row) {
  const io::UlogType type = t.fields[field].type;
  if (type == io::UlogType::float32) {
    // The shortest text that reads back to the same float (what ulog2csv writes).
    char text[32];
    const auto r = std::to_chars(text, text + sizeof text, static_cast<float>(t.value(field, row)));
    out.append(text, r.ptr);
    return;
  }
  if (type == io::UlogType::float64) {
    io::append_number(out, t.value(field, row));
    return;
  }
  const std::uint64_t raw = t.raw(field, row);
  if (!is_signed(type)) {
    fmt::format_to(std::back_inserter(out), "{}", raw);
    return;
  }
  const unsigned bits = static_cast<unsigned>(8 * io::type_size(type));
  const std::uint64_t sign = std::uint64_t{1} << (bits - 1);
  const std::int64_t v = (raw & sign) && bits < 64 ? static_cast<std::int64_t>(raw | ~((sign << 1) - 1))
                                                    : static_cast<std::int64_t>(raw);
  fmt::format_to(std::back_inserter(out), "{}", v);
}

// The topic as CSV text appended to `out`: its fields as pyulog names them
// (the header), one row per data message; integer fields as integers
// (exact, 64-bit included), float and double fields in the shortest text
// that reads back to the same float or double (as ulog2csv writes them).
// `seconds_field`, if not the default, is written in s instead of µs.
void append_topic_csv_header(std::string& out, const io::UlogTopic& t) {
  for (std::size_t f = 0; f < t.fields.size(); ++f) out += (f ? "," : "") + t.fields[f].name;
  out.push_back('\n');
}

void append_topic_csv_row(std::string& out, const io::UlogTopic& t, std::size_t row,
                          std::size_t seconds_field = static_cast<std::size_t>(-1)) {
  for (std::size_t f = 0; f < t.fields.size(); ++f) {
    if (f) out.push_back(',');
    if (f == seconds_field) io::append_number(out, t.value(f, row) / 1e6);  // µs → s, correctly rounded
    else append_field(out, t, f, row);
  }
  out.push_back('\n');
}

}  // namespace

bool is_ulog_input(const std::string& path) {
  if (path == "-") return false;
  // Only a regular file is looked into: a FIFO's bytes, once read, are gone.
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && io::is_ulog_file(path)) return true;
  const std::string ext = fs::path(path).extension().string();
  return ext == ".ulg" || ext == ".ULG";
}

std::string px4_rate_unit(std::string_view topic, std::string_view field) {
  static const std::pair<std::string_view, std::string_view> rates[] = {
      {"sensor_gyro", "x"},
      {"sensor_gyro", "y"},
      {"sensor_gyro", "z"},
      {"sensor_combined", "gyro_rad[0]"},
      {"sensor_combined", "gyro_rad[1]"},
      {"sensor_combined", "gyro_rad[2]"},
      {"vehicle_angular_velocity", "xyz[0]"},
      {"vehicle_angular_velocity", "xyz[1]"},
      {"vehicle_angular_velocity", "xyz[2]"}};
  for (const auto& [t, f] : rates)
    if (t == topic && f == field) return "radps";
  return "";
}

std::string px4_rate_unit_of(const std::string& topic_spec, const std::string& rate_cols, const char* option) {
  std::string name;
  unsigned instance = 0;
  if (!io::parse_topic_spec(topic_spec, name, instance)) return "";
  std::string unit;
  for (const std::string& c : column_names(rate_cols, option)) {
    const std::string u = px4_rate_unit(name, c);
    if (u.empty() || (!unit.empty() && u != unit)) return "";
    unit = u;
  }
  return unit;
}

void parse_topic_option(const std::string& text, std::string& name, unsigned& instance) {
  if (!io::parse_topic_spec(text, name, instance))
    throw RequestError(fmt::format("--topic '{}': expected NAME or NAME:INSTANCE (instance 0..255)", io::printable(text)));
}

namespace {

// The topic instance of `topic_spec`, read (only its data), and the index
// of `seconds_field` (none when empty): a DataError naming the log for a
// bad file, an unknown topic or instance, or a field it does not have.
struct TopicRead {
  io::UlogLog log;
  const io::UlogTopic* topic = nullptr;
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
    if (r.seconds == none) (void)io::topic_columns(r.log, t, {seconds_field});  // throws, listing the fields
    else if (!is_integer(t.fields[r.seconds].type))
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
  if (t.row_count() == 0) throw io::DataError(r.label + ": no data rows");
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
    append_topic_csv_row(out, *read->topic, row, read->seconds);
    out.pop_back();  // the line end
  };
  return record;
}

UlogScratch::UlogScratch(const std::string& ulog_path, const std::string& topic_spec, const std::string& seconds_field) {
  const TopicRead r = read_topic(ulog_path, topic_spec, seconds_field);
  topic_name_ = r.name;
  label_ = r.label;
  const io::UlogTopic& t = *r.topic;
  std::string tmpl = (fs::temp_directory_path() / "resotherm-ulog-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw io::DataError(fmt::format("{}: cannot create a temporary folder for it", label_));
  dir_ = tmpl;
  csv_path_ = (fs::path(dir_) / (topic_name_ + ".csv")).string();
  io::OutputFile out(csv_path_);
  append_topic_csv_header(out.buffer(), t);
  for (std::size_t row = 0; row < t.row_count(); ++row) {
    append_topic_csv_row(out.buffer(), t, row, r.seconds);
    out.flush_if_large();
  }
  out.commit();
}

UlogScratch::~UlogScratch() {
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
}

std::string UlogScratch::shown(std::string_view message) const {
  std::string out;
  std::size_t from = 0;
  for (std::size_t at; (at = message.find(csv_path_, from)) != std::string_view::npos;) {
    out.append(message.substr(from, at - from));
    std::size_t p = at + csv_path_.size();
    // ":LINE" and ":COL" after the path: line L is row L - 1 (the header is line 1).
    auto digits = [&](std::size_t q) {
      std::size_t e = q;
      while (e < message.size() && std::isdigit(static_cast<unsigned char>(message[e]))) ++e;
      return e;
    };
    out += label_;
    if (p + 1 < message.size() && message[p] == ':' && std::isdigit(static_cast<unsigned char>(message[p + 1]))) {
      const std::size_t e = digits(p + 1);
      const std::size_t line = std::stoul(std::string(message.substr(p + 1, e - p - 1)));
      out += fmt::format(", row {}", line > 1 ? line - 1 : line);
      p = e;
      if (p + 1 < message.size() && message[p] == ':' && std::isdigit(static_cast<unsigned char>(message[p + 1])))
        p = digits(p + 1);  // the column: the message names the field
    }
    from = p;
  }
  out.append(message.substr(from));
  for (std::size_t at; (at = out.find("no column '")) != std::string::npos;) out.replace(at, 11, "no field '");
  for (std::size_t at; (at = out.find("(columns: ")) != std::string::npos;) out.replace(at, 10, "(fields: ");
  return out;
}

std::string convert_topic(const std::string& ulog_path, const std::string& topic_spec, const std::string& out_path) {
  std::string name;
  unsigned instance = 0;
  parse_topic_option(topic_spec, name, instance);
  io::check_output_not_input(out_path, {ulog_path});
  const io::UlogLog log = io::read_ulog(ulog_path, {.topics = {name}, .keep_info = false, .keep_messages = false});
  const io::UlogTopic& t = log.topic(name, instance);
  io::OutputFile out(out_path);
  append_topic_csv_header(out.buffer(), t);
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    append_topic_csv_row(out.buffer(), t, r);
    out.flush_if_large();
  }
  out.commit();
  if (out_path == "-") return {};
  return fmt::format("convert: {} rows of {}:{} ({} fields) -> {}", t.row_count(), name, instance, t.fields.size(), out_path);
}

}  // namespace resotherm::workflow
