#pragma once
// Internal to the workflow module: a ULog topic's rows as CSV text, as
// pyulog's ulog2csv writes them (`convert`, and a topic record's row text).
#include <cstddef>
#include <string>

#include "resotherm/io/ulog_reader.hpp"

namespace resotherm::workflow::detail {

// The header: the fields as pyulog names them, then a line end.
void append_topic_csv_header(std::string& out, const io::UlogTopic& t);
// Row `row`, then a line end: integer fields as integers (exact, 64-bit
// included), float and double fields in the shortest text that reads back
// to the same float or double; field `seconds_field`, if not the default,
// in s instead of µs.
void append_topic_csv_row(std::string& out, const io::UlogTopic& t, std::size_t row,
                          std::size_t seconds_field = static_cast<std::size_t>(-1));

}  // namespace resotherm::workflow::detail
