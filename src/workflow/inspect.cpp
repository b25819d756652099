#include "resotherm/workflow/inspect.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

#include "resotherm/core/rate_unit.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/ulog_reader.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/ulog_topic.hpp"

namespace resotherm::workflow {
namespace {

bool is_integer(io::UlogType t) { return t != io::UlogType::float32 && t != io::UlogType::float64; }

// The unit a CSV column's name ends in, as inspect prints it ("" unknown):
// the rate units of core/rate_unit.hpp, then time, frequency, temperature.
std::string unit_of_name(const std::string& column) {
  if (const std::string_view s = core::symbol(core::rate_unit_of_column(column)); !s.empty()) return std::string(s);
  std::string lower;
  for (char c : column) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  static const std::pair<std::string_view, std::string_view> suffixes[] = {
      {"_c_per_min", "°C/min"}, {"_ppm", "ppm"}, {"_khz", "kHz"}, {"_hz", "Hz"}, {"_ms", "ms"},
      {"_us", "µs"},            {"_s", "s"},     {"_c", "°C"},    {"_k", "K"}};
  for (const auto& [suffix, unit] : suffixes)
    if (lower.size() > suffix.size() && lower.ends_with(suffix)) return std::string(unit);
  return "";
}

std::string delimiter_name(char d) {
  switch (d) {
    case ',': return "comma";
    case ';': return "semicolon";
    case '\t': return "tab";
    case '|': return "pipe";
  }
  return fmt::format("'{}'", d);
}

std::string ulog_inspect_text(const io::UlogLog& log) {
  std::string out = fmt::format("{}: ULog version {}, {} topic instances with data", log.path, log.version, log.topics.size());
  if (const auto hw = log.info.find("ver_hw"); hw != log.info.end()) out += fmt::format(", ver_hw {}", io::printable(hw->second, 64));
  if (!log.appended_offsets.empty()) out += fmt::format(", {} appended-data offsets", log.appended_offsets.size());
  if (!log.dropouts.empty()) out += fmt::format(", {} dropouts", log.dropouts.size());
  out += "\n";
  for (const io::UlogTopic& t : log.topics) {
    const std::size_t rows = t.row_count();
    const double first = static_cast<double>(t.timestamp_us(0)), last = static_cast<double>(t.timestamp_us(rows - 1));
    const double duration_s = (last - first) / 1e6;
    out += fmt::format("{}:{}  {} rows", t.name, t.multi_id, rows);
    if (rows > 1 && duration_s > 0)
      out += fmt::format("  {:.6g} Hz  {:.6g} s", static_cast<double>(rows - 1) / duration_s, duration_s);
    out += "\n ";
    const auto constants = io::constant_fields(t);
    for (std::size_t f = 0; f < t.fields.size(); ++f) {
      out += fmt::format(" {} {}", t.fields[f].name, io::type_name(t.fields[f].type));
      // A constant integer field is an identity (device_id): shown.
      if (rows > 1 && is_integer(t.fields[f].type) && t.fields[f].name != "timestamp")
        for (const auto& c : constants)
          if (c.first == t.fields[f].name && c.second != 0) out += fmt::format(" = {}", io::format_number(c.second));
      out += f + 1 < t.fields.size() ? "," : "\n";
    }
  }
  return out;
}

std::string csv_inspect_text(const std::string& path, const std::string& delimiter) {
  io::CsvReader reader(path, {.delimiter = io::delimiter_option(delimiter)});
  std::size_t rows = 0;
  while (reader.next()) ++rows;
  std::string out = fmt::format("{}: CSV, {} columns, {} rows, {} delimiter\n", io::shown_path(path),
                                reader.column_count(), rows, delimiter_name(reader.delimiter()));
  std::size_t width = 6;
  for (const auto& n : reader.header()) width = std::max(width, n.size());
  out += fmt::format("  {:<{}}  unit (from the name)\n", "column", width);
  for (const auto& n : reader.header()) {
    const std::string unit = unit_of_name(n);
    out += fmt::format("  {:<{}}  {}\n", io::printable(n, 64), width, unit.empty() ? "-" : unit);
  }
  return out;
}

}  // namespace

std::string inspect_text(const std::string& path, const std::string& delimiter) {
  if (is_ulog_input(path)) {
    if (!delimiter.empty()) throw RequestError("inspect: --delimiter is for a CSV, not a ULog");
    return ulog_inspect_text(io::read_ulog(path, {.keep_messages = false}));
  }
  return csv_inspect_text(path, delimiter);
}

}  // namespace resotherm::workflow
