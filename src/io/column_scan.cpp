#include "resotherm/io/column_scan.hpp"

#include <fcntl.h>
#include <sys/mman.h>  // madvise of the columns
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string_view>
#include <thread>

#include "resotherm/io/column_list.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::io {
namespace {

// The input file, read with pread only: a memory map died of SIGBUS when
// the file shrank while it was read; pread then reports a short
// read, which is a DataError.
class InputFile {
 public:
  explicit InputFile(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw DataError(path + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw DataError(path + ": changed while being read (no longer a regular file)");
    }
    size_ = static_cast<std::size_t>(st.st_size);
  }
  ~InputFile() { ::close(fd_); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  int fd() const { return fd_; }
  std::size_t size() const { return size_; }

 private:
  int fd_ = -1;
  std::size_t size_ = 0;
};

// Bytes [from, from + n) of the file; fewer if it ends (or shrank) sooner.
std::vector<char> read_at(int fd, std::size_t from, std::size_t n) {
  std::vector<char> buf(n);
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd, buf.data() + got, n - got, static_cast<off_t>(from + got));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  buf.resize(got);
  return buf;
}

// Calls f(block, bytes) over the file's first `bytes` bytes, 64 KiB at a
// time, until f returns false.
template <typename F>
void for_each_block(int fd, std::size_t bytes, F f) {
  constexpr std::size_t block = 1 << 16;
  for (std::size_t at = 0; at < bytes; at += block) {
    const std::vector<char> b = read_at(fd, at, std::min(block, bytes - at));
    if (b.empty() || !f(b.data(), b.size())) return;
  }
}

// A fault found by a worker: byte offset of the line and of the cell.
struct Fault {
  std::size_t line_pos = static_cast<std::size_t>(-1);
  std::size_t cell_pos = 0;
  std::string what;
  bool whole_line = false;  // the message names the line only, no column
};

// Long columns: ask for 2 MiB pages before the first touch (thousands fewer
// page faults, the larger part of the time on a busy machine).
void huge_page_hint(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t huge = std::uintptr_t{1} << 21;
  const auto p = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t a = (p + huge - 1) & ~(huge - 1);
  const std::uintptr_t e = (p + bytes) & ~(huge - 1);
  if (e > a) ::madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
}

// The offset of the first line starting at or after `pos` (size if none),
// by pread of small windows: searching the mapping instead would fault in
// (and count in the RSS) 64 KiB of file pages around every chunk boundary.
std::size_t line_start_at_or_after(int fd, std::size_t pos, std::size_t size) {
  if (pos == 0 || pos >= size) return std::min(pos, size);
  char window[4096];
  for (std::size_t at = pos - 1; at < size;) {  // a '\n' at pos − 1 means a line starts at pos
    const ssize_t r = ::pread(fd, window, std::min(sizeof window, size - at), static_cast<off_t>(at));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return size;  // the reader then reports the short read
    const void* nl = std::memchr(window, '\n', static_cast<std::size_t>(r));
    if (nl) return at + static_cast<std::size_t>(static_cast<const char*>(nl) - window) + 1;
    at += static_cast<std::size_t>(r);
  }
  return size;
}

// The first ',' or '\n' at or after p (end if none), eight bytes at a time.
const char* delimiter_at_or_after(const char* p, const char* end) {
  if constexpr (std::endian::native == std::endian::little) {
    constexpr std::uint64_t ones = 0x0101010101010101ULL;
    // High bit of each byte set iff the byte is non-zero (no carries across
    // bytes).
    const auto nonzero = [](std::uint64_t x) { return ((x & (0x7F * ones)) + 0x7F * ones) | x; };
    while (end - p >= 8) {
      std::uint64_t v;
      std::memcpy(&v, p, 8);
      const std::uint64_t hit = ~(nonzero(v ^ (',' * ones)) & nonzero(v ^ ('\n' * ones))) & (0x80 * ones);
      if (hit) return p + std::countr_zero(hit) / 8;
      p += 8;
    }
  }
  while (p < end && *p != ',' && *p != '\n') ++p;
  return p;
}

// No quote and no CR that does not start a CRLF: what the parser below reads.
bool plain_text(const char* b, std::size_t n) {
  if (std::memchr(b, '"', n) != nullptr) return false;
  const char* const e = b + n;
  for (const char* p = b; (p = static_cast<const char*>(std::memchr(p, '\r', static_cast<std::size_t>(e - p))));) {
    if (p + 1 == e || p[1] != '\n') return false;
    p += 2;
  }
  return true;
}

std::size_t line_number_of(int fd, std::size_t pos) {
  std::size_t lines = 1;
  for_each_block(fd, pos, [&](const char* b, std::size_t n) {
    lines += static_cast<std::size_t>(std::count(b, b + n, '\n'));
    return true;
  });
  return lines;
}

// The offset just after the first `lines` line ends (size if fewer).
std::size_t offset_after_lines(int fd, std::size_t lines, std::size_t size) {
  std::size_t at = 0, left = lines;
  if (left == 0) return 0;
  std::size_t found = size;
  for_each_block(fd, size, [&](const char* b, std::size_t n) {
    for (const char* p = b; (p = static_cast<const char*>(std::memchr(p, '\n', n - static_cast<std::size_t>(p - b))));) {
      ++p;
      if (--left == 0) {
        found = at + static_cast<std::size_t>(p - b);
        return false;
      }
    }
    at += n;
    return true;
  });
  return found;
}

}  // namespace

std::vector<std::string> read_header(const std::string& path) {
  CsvReader reader(path);
  return reader.header();
}

ScannedColumns scan_columns(const std::string& path, const std::vector<std::string>& names,
                            const ColumnScanOptions& options) {
  if (names.empty()) throw DataError(path + ": no columns asked for");
  ScannedColumns out;
  out.names = names;
  std::vector<char> summarised(names.size(), 0), may_miss(names.size(), 0);
  for (std::size_t i = 0; i < names.size(); ++i) {
    summarised[i] = std::find(options.summarise.begin(), options.summarise.end(), names[i]) != options.summarise.end();
    may_miss[i] = std::find(options.missing.begin(), options.missing.end(), names[i]) != options.missing.end();
  }
  out.steps.resize(names.size());
  auto stream = [&] {  // stdin, a pipe, an empty file, CSV beyond plain: the streaming reader
    ColumnTableOptions table_options;
    table_options.delimiter = options.delimiter;
    table_options.missing = options.missing;
    ColumnTable t = read_columns(path, names, table_options);
    out.header = names;
    out.values = std::move(t.values);
    out.row_count = t.rows();
    out.line_numbers = std::move(t.line_numbers);
    for (std::size_t i = 0; i < names.size(); ++i) {
      std::vector<double>& v = out.values[i];
      if (summarised[i]) {
        for (double x : v) out.steps[i].add(x);
        std::vector<double>().swap(v);
      } else {
        v.reserve(v.size() + options.reserve_extra);
      }
    }
    return out;
  };
  // A pipe or device is opened once, by the streaming reader: opening it
  // here as well took the data from the writer (adev read a FIFO twice).
  struct stat st {};
  if (path == "-" || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0) return stream();
  const InputFile file(path);
  const int fd = file.fd();
  const std::size_t size = file.size();
  // The header by the streaming reader, so that it follows the same rules
  // (comments, blanks trimmed, empty or duplicate names, binary data); the
  // data start on the physical line after it.
  std::size_t header_lines = 0;
  {
    CsvReader reader(path, {.delimiter = options.delimiter});
    // Another delimiter, a quoted line break or a CR-only line end in the
    // header: the streaming reader's rules, by the streaming reader.
    if (!reader.plain()) return stream();
    out.header = reader.header();
    header_lines = reader.line_number();
  }
  const std::size_t next = offset_after_lines(fd, header_lines, size);
  const std::size_t ncols = out.header.size();
  std::vector<int> slot(ncols, -1);
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto it = std::find(out.header.begin(), out.header.end(), names[i]);
    if (it == out.header.end()) {
      throw DataError(path + ": no column '" + printable(names[i], 64) + "' (columns: " + column_list(out.header) + ")");
    }
    slot[static_cast<std::size_t>(it - out.header.begin())] = static_cast<int>(i);
  }
  const std::size_t data_begin = next;

  // The data in chunks of whole lines (64 KiB by default), taken in file
  // order from a shared counter by the threads. A chunk is parsed into a batch of values
  // per column, and finished batches are appended to the final columns in
  // file order by whichever thread completes the next one, then their
  // buffers go back to a pool: the columns (reserved for the file's rows as
  // estimated from its first lines) are the only large memory touched, once
  // and while the parsing goes on. (Memory touched for the first time costs
  // its page clearing, so the batch buffers are reused.)
  const std::size_t chunk_bytes = std::max<std::size_t>(1, options.chunk_bytes);
  std::vector<std::size_t> cut{data_begin};
  while (cut.back() < size) cut.push_back(line_start_at_or_after(fd, std::min(size, cut.back() + chunk_bytes), size));
  const std::size_t chunks = cut.size() - 1;
  unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::clamp<std::size_t>(chunks, 1, threads));
  const std::vector<char> head = read_at(fd, data_begin, std::min<std::size_t>(size - data_begin, 1 << 16));
  const std::size_t sample = head.size();
  const auto sample_lines = static_cast<std::size_t>(std::count(head.begin(), head.end(), '\n'));
  const std::size_t line_bytes = sample_lines ? std::max<std::size_t>(1, sample / sample_lines) : 1;
  const auto rows_in = [line_bytes](std::size_t bytes) {  // estimated, with 1/16 to spare
    const std::size_t rows = bytes / line_bytes;
    return rows + rows / 16;
  };
  const std::size_t chunk_rows = rows_in(chunk_bytes) + 64;
  const std::size_t column_rows = rows_in(size - data_begin) + options.reserve_extra + 1024;
  out.values.resize(names.size());
  for (std::size_t k = 0; k < names.size(); ++k)
    if (!summarised[k]) {
      std::vector<double>& v = out.values[k];
      v.reserve(column_rows);
      huge_page_hint(v.data(), v.capacity() * sizeof(double));
    }

  struct Batch {
    std::vector<std::vector<double>> values;  // per column (empty if summarised)
    std::vector<StepSummary> steps;           // per column (if summarised)
    std::size_t rows = 0;
    Fault fault;
    bool done = false;
  };
  std::vector<Batch> batches(chunks);
  std::vector<std::vector<double>> pool;  // spare batch buffers
  std::mutex lock;                        // guards pool, batches[].done, appended, out.*
  std::size_t appended = 0;               // batches [0, appended) are in out
  std::atomic<std::size_t> next_chunk{0};
  std::atomic<bool> stop{false};
  // A quote or a CR-only line end in the data: the file is read again by the
  // streaming reader, which has the rules for them (identical results by
  // construction; plain files, the large ones, stay on this path).
  std::atomic<bool> irregular{false};

  // Called with `lock` held after a batch is done: moves every finished
  // batch that is next in file order into the columns.
  auto append_ready = [&] {
    for (; appended < chunks && batches[appended].done; ++appended) {
      Batch& b = batches[appended];
      if (b.fault.line_pos != static_cast<std::size_t>(-1)) return;  // reported after the join
      out.row_count += b.rows;
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (summarised[k]) {
          out.steps[k].append(b.steps[k]);
          continue;
        }
        std::vector<double>& v = out.values[k];
        v.insert(v.end(), b.values[k].begin(), b.values[k].end());
        b.values[k].clear();
        pool.push_back(std::move(b.values[k]));
      }
      b.values.clear();
    }
  };

  // One pass per line: a wanted cell is read by from_chars straight from the
  // buffer, which also finds its end; anything unusual (blanks, '+', a bad
  // cell) goes through parse_number for the exact rules and message.
  // Each thread reads its chunks with pread into a buffer of its own (no
  // page faults on the file, no file pages in this process's memory).
  auto work = [&] {
    // Cells are staged per column and moved on in bulk: the parsing loop
    // then keeps its counters and pointers in registers (across the opaque
    // from_chars call, state reachable from memory is stored and reloaded
    // per cell: that was about half of the reading time).
    constexpr std::size_t stage_rows = 1024;
    std::vector<double> stage(names.size() * stage_rows);
    std::vector<char> buf;
    Batch* batch = nullptr;
    auto flush = [&](std::size_t count) {
      batch->rows += count;
      for (std::size_t k = 0; k < names.size(); ++k) {
        const double* v = stage.data() + k * stage_rows;
        if (summarised[k]) {
          StepSummary s = batch->steps[k];
          for (std::size_t i = 0; i < count; ++i) s.add(v[i]);
          batch->steps[k] = s;
        } else {
          batch->values[k].insert(batch->values[k].end(), v, v + count);
        }
      }
    };
    // Parses the whole lines of [p, end); `off` is the file offset of p.
    auto parse = [&](const char* p, const char* const end, std::size_t off) -> bool {
      const char* const origin = p;
      auto at = [&](const char* q) { return off + static_cast<std::size_t>(q - origin); };
      double* const staged_values = stage.data();
      const int* const slots = slot.data();
      const std::size_t fields = ncols;
      std::size_t staged = 0;  // rows in the stage
      while (p < end) {
        // Blank (a lone CR too: a chunk ends after a LF or at the end of the
        // file) or a comment.
        if (*p == '\n' || (*p == '\r' && (p + 1 == end || p[1] == '\n')) || *p == '#') {
          const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
          p = nl ? static_cast<const char*>(nl) + 1 : end;
          continue;
        }
        const char* const line = p;
        std::size_t field = 0;
        // A bad cell is reported as the streaming reader would: after the
        // row's cell count is checked, and the first in the order the
        // columns were asked for.
        int bad_target = -1;
        const char* extra_cell = nullptr;  // the first cell beyond the header's
        for (;;) {
          const char* const cell = p;
          if (field == fields) extra_cell = cell;
          const int target = field < fields ? slots[field] : -1;
          bool parsed = false;
          double v = 0.0;
          if (target >= 0) {
            const auto [ptr, ec] = std::from_chars(p, end, v);
            const bool at_end =
                ptr == end || *ptr == ',' || *ptr == '\n' || (*ptr == '\r' && (ptr + 1 == end || ptr[1] == '\n'));
            if (ec == std::errc() && ptr != p && at_end && std::isfinite(v) && *p != '+') {
              p = ptr;
              parsed = true;
            }
          }
          if (!parsed) p = delimiter_at_or_after(p, end);
          if (target >= 0 && !parsed) {
            const char* cell_end = p;
            if (cell_end > cell && cell_end[-1] == '\r' && (p == end || *p == '\n')) --cell_end;
            const std::string_view text(cell, static_cast<std::size_t>(cell_end - cell));
            ParsedNumber n = parse_number(text);
            if (may_miss[static_cast<std::size_t>(target)] &&
                (n.problem == NumberProblem::empty || n.problem == NumberProblem::nan))
              n = {std::numeric_limits<double>::quiet_NaN(), NumberProblem::none};  // a missing sample
            if (n.problem != NumberProblem::none && (bad_target < 0 || target < bad_target)) {
              const std::string shown = printable(text);
              batch->fault = {at(line), at(cell),
                              "column '" + out.header[field] + "': " +
                                  (n.problem == NumberProblem::empty ? std::string("cell ") : "'" + shown + "' ") +
                                  std::string(describe(n.problem))};
              bad_target = target;
            }
            v = n.value;
          }
          if (target >= 0) staged_values[static_cast<std::size_t>(target) * stage_rows + staged] = v;
          if (p < end && *p == '\r' && (p + 1 == end || p[1] == '\n')) ++p;
          ++field;
          if (p < end && *p == ',') {
            ++p;
            continue;
          }
          break;
        }
        if (field != fields) {  // at the first cell too many, or where the missing ones would start
          const char* row_end = p;
          if (row_end > line && row_end[-1] == '\r') --row_end;
          batch->fault = {at(line), at(field > fields ? extra_cell : row_end), cell_count_problem(field, fields)};
          return false;
        }
        if (p < end) ++p;  // the '\n'
        if (bad_target >= 0) return false;
        if (++staged == stage_rows) {
          flush(staged);
          staged = 0;
        }
      }
      flush(staged);
      return true;
    };
    auto read_chunk = [&](std::size_t from, std::size_t to) -> bool {
      buf.resize(to - from);
      for (std::size_t got = 0; got < to - from;) {
        const ssize_t r = ::pread(fd, buf.data() + got, to - from - got, static_cast<off_t>(from + got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) {
          batch->fault = {from, from, std::string("cannot read: ") + (r < 0 ? std::strerror(errno) : "file shrank"),
                          true};
          return false;
        }
        got += static_cast<std::size_t>(r);
      }
      return true;
    };
    // An index once taken is always parsed, so every chunk before a faulty
    // one is parsed too and the first fault in file order is found.
    while (!stop.load(std::memory_order_relaxed)) {
      const std::size_t i = next_chunk.fetch_add(1);
      if (i >= chunks) break;
      batch = &batches[i];
      batch->steps.resize(names.size());
      batch->values.resize(names.size());
      {
        const std::lock_guard<std::mutex> guard(lock);
        for (std::size_t k = 0; k < names.size(); ++k)
          if (!summarised[k] && !pool.empty()) {
            batch->values[k] = std::move(pool.back());
            pool.pop_back();
          }
      }
      for (std::size_t k = 0; k < names.size(); ++k)
        if (!summarised[k]) batch->values[k].reserve(chunk_rows);
      bool ok = read_chunk(cut[i], cut[i + 1]);
      if (ok && !plain_text(buf.data(), buf.size())) {
        irregular = true;
        ok = false;
      }
      if (ok) {
        // A NUL byte anywhere, comment lines included, is binary data, as
        // for the streaming reader; the lines before it are parsed first,
        // since an earlier fault is the one to report.
        const char* const b = buf.data();
        const auto* nul = static_cast<const char*>(std::memchr(b, '\0', buf.size()));
        const char* stop_at = b + buf.size();
        if (nul) {
          const auto* nl = static_cast<const char*>(::memrchr(b, '\n', static_cast<std::size_t>(nul - b)));
          stop_at = nl ? nl + 1 : b;
        }
        ok = parse(b, stop_at, cut[i]);
        if (ok && nul) {
          const std::size_t pos = cut[i] + static_cast<std::size_t>(stop_at - b);
          batch->fault = {pos, pos, "binary data (NUL byte): not a CSV text file", true};
          ok = false;
        }
      }
      if (!ok) stop = true;
      const std::lock_guard<std::mutex> guard(lock);
      batch->done = true;
      append_ready();
    }
  };
  {
    std::vector<std::thread> pool_threads;
    for (unsigned t = 1; t < threads; ++t) pool_threads.emplace_back(work);
    work();
    for (auto& th : pool_threads) th.join();
  }
  if (irregular) {
    out = ScannedColumns{};
    out.names = names;
    out.steps.resize(names.size());
    return stream();
  }
  for (const Batch& b : batches) {  // in file order: the first fault is the earliest
    const Fault& f = b.fault;
    if (f.line_pos != static_cast<std::size_t>(-1)) {
      const std::size_t line = line_number_of(fd, f.line_pos);
      throw DataError(path + ":" + std::to_string(line) +
                      (f.whole_line ? "" : ":" + std::to_string(f.cell_pos - f.line_pos + 1)) + ": " + f.what);
    }
  }
  for (std::size_t k = 0; k < names.size(); ++k)
    if (!summarised[k]) out.values[k].reserve(out.row_count + options.reserve_extra);
  if (out.row_count == 0) throw DataError(path + ": header only, no data rows");
  return out;
}

void StepSummary::add(double v) noexcept {
  if (count > 0) {
    min_step = std::min(min_step, v - last);
    max_step = std::max(max_step, v - last);
  } else {
    first = v;
  }
  last = v;
  ++count;
}

void StepSummary::append(const StepSummary& later) noexcept {
  if (later.count == 0) return;
  if (count == 0) {
    *this = later;
    return;
  }
  const double joint = later.first - last;  // the step across the boundary
  min_step = std::min({min_step, joint, later.min_step});
  max_step = std::max({max_step, joint, later.max_step});
  last = later.last;
  count += later.count;
}

namespace {

// Only a regular file can be read again (stdin and pipes are read once).
bool rereadable(const std::string& path) { return path != "-" && std::filesystem::is_regular_file(path); }

// Advances `reader` to data row `row`; false if the file has fewer rows.
bool seek_row(CsvReader& reader, std::size_t row) {
  for (std::size_t r = 0; reader.next(); ++r)
    if (r == row) return true;
  return false;
}

}  // namespace

CellPosition cell_position(const std::string& path, char delimiter, std::size_t row, const std::string& column) {
  if (!rereadable(path)) return {};
  CsvReader reader(path, {.delimiter = delimiter});
  const std::size_t index = reader.column(column);
  return seek_row(reader, row) ? reader.position(index) : CellPosition{};
}

DataError cell_error(const std::string& path, char delimiter, std::size_t row,
                     const std::vector<std::size_t>& line_numbers, const std::string& column, std::string_view what) {
  const CellPosition at = cell_position(path, delimiter, row, column);
  const std::string where =
      at.line ? std::to_string(at.line) + ":" + std::to_string(at.col)
              : std::to_string(row < line_numbers.size() ? line_numbers[row] : 0);
  return DataError(shown_path(path) + ":" + where + ": column '" + column + "': " + std::string(what));
}

}  // namespace resotherm::io
