// libFuzzer target: arbitrary bytes as a ULog through io::parse_ulog (all
// topics, info and messages kept), every topic's columns and constant
// fields, and a second reading of the first topic alone (UlogOptions::topics,
// info and messages skipped). Any crash, sanitizer report, exception other
// than io::DataError, or a topic whose rows differ between the two readings
// is a bug. Build and run: `make fuzz` (clang, ASan + UBSan).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/ulog_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace resotherm::io;
  const std::span<const std::uint8_t> bytes(data, size);
  UlogLog log;
  try {
    log = parse_ulog(bytes, "fuzz.ulg");
  } catch (const DataError&) {
    return 0;
  }
  if (log.topics.empty()) std::abort();  // "no data" is a DataError
  double sum = 0;
  for (const UlogTopic& t : log.topics) {
    if (t.row_count() == 0 || t.rows.size() != t.row_count() * t.row_bytes) std::abort();
    for (const UlogField& f : t.fields)
      if (f.offset + type_size(f.type) > t.row_bytes) std::abort();
    const ColumnTable c = topic_columns(log, t);
    for (const auto& column : c.values) sum += column.empty() ? 0.0 : column.back();
    (void)constant_fields(t);
    (void)log.topic(t.name, t.multi_id);
  }
  (void)sum;
  const UlogTopic& first = log.topics.front();
  UlogLog one;
  try {
    one = parse_ulog(bytes, "fuzz.ulg", {.topics = {first.name}, .keep_info = false, .keep_messages = false});
  } catch (const DataError&) {
    std::abort();  // the same bytes read before
  }
  const UlogTopic& again = one.topic(first.name, first.multi_id);
  if (again.rows != first.rows || !one.info.empty() || !one.messages.empty()) std::abort();
  return 0;
}
