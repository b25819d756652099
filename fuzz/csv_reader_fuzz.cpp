// libFuzzer target: arbitrary bytes through the CSV reader, the number parser
// and the model reader, and the fast column scanner against the streaming
// reader (tiny chunks, two threads): the same values bit for bit or the same
// message. Any crash, sanitizer report, exception other than io::DataError
// or disagreement is a bug. Build and run: `make fuzz` (clang, ASan + UBSan).
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"

namespace {

// The bytes as a file the readers can open by path.
std::string as_file(const uint8_t* data, size_t size) {
  static int fd = memfd_create("fuzz-input", 0);
  ftruncate(fd, 0);
  pwrite(fd, data, size, 0);
  return "/proc/self/fd/" + std::to_string(fd);
}

// Every column of the header through scan_columns and read_columns.
void scan_like_stream(const std::string& path) {
  std::vector<std::string> names;
  try {
    names = resotherm::io::CsvReader(path).header();
  } catch (const resotherm::io::DataError&) {
    return;
  }
  std::string scan_error, stream_error;
  resotherm::io::ScannedColumns scanned;
  resotherm::io::ColumnTable streamed;
  resotherm::io::ColumnScanOptions tiny;
  tiny.threads = 2;
  tiny.chunk_bytes = 7;
  try {
    scanned = resotherm::io::scan_columns(path, names, tiny);
  } catch (const resotherm::io::DataError& e) {
    scan_error = e.what();
  }
  try {
    streamed = resotherm::io::read_columns(path, names);
  } catch (const resotherm::io::DataError& e) {
    stream_error = e.what();
  }
  if (scan_error != stream_error) std::abort();
  if (!scan_error.empty()) return;
  for (std::size_t k = 0; k < names.size(); ++k)
    if (scanned.values[k].size() != streamed.values[k].size() ||
        std::memcmp(scanned.values[k].data(), streamed.values[k].data(), scanned.values[k].size() * sizeof(double)))
      std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace resotherm::io;
  (void)parse_number(std::string_view(reinterpret_cast<const char*>(data), size));
  const std::string path = as_file(data, size);
  try {
    CsvReader reader(path);
    double sum = 0;
    while (reader.next())
      for (std::size_t i = 0; i < reader.column_count(); ++i) {
        try {
          sum += reader.number(i);
        } catch (const DataError&) {
        }
      }
    (void)sum;
  } catch (const DataError&) {
  }
  scan_like_stream(path);
  try {
    (void)read_model(path);
  } catch (const DataError&) {
  }
  return 0;
}
