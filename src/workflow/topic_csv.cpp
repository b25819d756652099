#include "topic_csv.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <iterator>

#include "resotherm/io/number_text.hpp"

namespace resotherm::workflow::detail {
namespace {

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

}  // namespace

void append_topic_csv_header(std::string& out, const io::UlogTopic& t) {
  for (std::size_t f = 0; f < t.fields.size(); ++f) out += (f ? "," : "") + t.fields[f].name;
  out.push_back('\n');
}

void append_topic_csv_row(std::string& out, const io::UlogTopic& t, std::size_t row, std::size_t seconds_field) {
  for (std::size_t f = 0; f < t.fields.size(); ++f) {
    if (f) out.push_back(',');
    if (f == seconds_field) io::append_number(out, t.value(f, row) / 1e6);  // µs → s, correctly rounded
    else append_field(out, t, f, row);
  }
  out.push_back('\n');
}

}  // namespace resotherm::workflow::detail
