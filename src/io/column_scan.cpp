#include "resotherm/io/column_scan.hpp"

#include <fcntl.h>
#include <sys/mman.h>  // madvise of the columns
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/core.h>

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
#include <optional>
#include <string_view>
#include <thread>
#include <utility>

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
    if (fd_ < 0) throw DataError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw DataError(fmt::format("{}: changed while being read (no longer a regular file)", path));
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

namespace {

// Which asked-for columns are summarised (a StepSummary, values not kept)
// and which may miss samples (an empty or NaN cell read as NaN).
struct ColumnRoles {
  std::vector<char> summarised, may_miss;  // per asked-for column
};

ColumnRoles column_roles(const std::vector<std::string>& names, const ColumnScanOptions& options) {
  ColumnRoles r{std::vector<char>(names.size(), 0), std::vector<char>(names.size(), 0)};
  for (std::size_t i = 0; i < names.size(); ++i) {
    r.summarised[i] = std::find(options.summarise.begin(), options.summarise.end(), names[i]) != options.summarise.end();
    r.may_miss[i] = std::find(options.missing.begin(), options.missing.end(), names[i]) != options.missing.end();
  }
  return r;
}

// stdin, a pipe, an empty file, CSV beyond plain: the streaming reader.
ScannedColumns scan_streaming(const std::string& path, const std::vector<std::string>& names,
                              const ColumnScanOptions& options, const ColumnRoles& roles) {
  ScannedColumns out;
  out.names = names;
  out.steps.resize(names.size());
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
    if (roles.summarised[i]) {
      for (double x : v) out.steps[i].add(x);
      std::vector<double>().swap(v);
    } else {
      v.reserve(v.size() + options.reserve_extra);
    }
  }
  return out;
}

// The header of a plain file, read by the streaming reader so that it
// follows the same rules (comments, blanks trimmed, empty or duplicate
// names, binary data): its names and the physical lines it takes; nothing
// when the header is not plain (another delimiter, a quoted line break or
// a CR-only line end: the streaming reader's rules, by the streaming reader).
std::optional<std::pair<std::vector<std::string>, std::size_t>> plain_header(const std::string& path,
                                                                              const ColumnScanOptions& options) {
  CsvReader reader(path, {.delimiter = options.delimiter});
  if (!reader.plain()) return std::nullopt;
  return std::pair{reader.header(), reader.line_number()};
}

// For each header column, the index of the asked-for column it fills (-1: none).
std::vector<int> column_slots(const std::string& path, const std::vector<std::string>& header,
                              const std::vector<std::string>& names) {
  std::vector<int> slot(header.size(), -1);
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto it = std::find(header.begin(), header.end(), names[i]);
    if (it == header.end())
      throw DataError(fmt::format("{}: no column '{}' (columns: {})", path, printable(names[i], 64), column_list(header)));
    slot[static_cast<std::size_t>(it - header.begin())] = static_cast<int>(i);
  }
  return slot;
}

// The data in chunks of whole lines (64 KiB by default), and how many rows
// to reserve: per chunk batch and per column (estimated from the first
// lines, with 1/16 to spare).
struct ChunkPlan {
  std::vector<std::size_t> cut;  // chunk i is [cut[i], cut[i + 1])
  unsigned threads = 1;
  std::size_t chunk_rows = 0;
  std::size_t column_rows = 0;
  std::size_t chunks() const { return cut.size() - 1; }
};

ChunkPlan plan_chunks(int fd, std::size_t data_begin, std::size_t size, const ColumnScanOptions& options) {
  ChunkPlan plan;
  const std::size_t chunk_bytes = std::max<std::size_t>(1, options.chunk_bytes);
  plan.cut = {data_begin};
  while (plan.cut.back() < size)
    plan.cut.push_back(line_start_at_or_after(fd, std::min(size, plan.cut.back() + chunk_bytes), size));
  unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  plan.threads = static_cast<unsigned>(std::clamp<std::size_t>(plan.chunks(), 1, threads));
  const std::vector<char> head = read_at(fd, data_begin, std::min<std::size_t>(size - data_begin, 1 << 16));
  const std::size_t sample = head.size();
  const auto sample_lines = static_cast<std::size_t>(std::count(head.begin(), head.end(), '\n'));
  const std::size_t line_bytes = sample_lines ? std::max<std::size_t>(1, sample / sample_lines) : 1;
  const auto rows_in = [line_bytes](std::size_t bytes) {  // estimated, with 1/16 to spare
    const std::size_t rows = bytes / line_bytes;
    return rows + rows / 16;
  };
  plan.chunk_rows = rows_in(chunk_bytes) + 64;
  plan.column_rows = rows_in(size - data_begin) + options.reserve_extra + 1024;
  return plan;
}

// One chunk's values, parsed by one thread.
struct Batch {
  std::vector<std::vector<double>> values;  // per column (empty if summarised)
  std::vector<StepSummary> steps;           // per column (if summarised)
  std::size_t rows = 0;
  Fault fault;
  bool done = false;
};

// What the threads share. Chunks are taken in file order from a shared
// counter; a chunk is parsed into a batch of values per column, and
// finished batches are appended to the final columns in file order by
// whichever thread completes the next one, then their buffers go back to a
// pool: the columns (reserved for the file's rows) are the only large
// memory touched, once and while the parsing goes on. (Fresh memory is
// slow: touching it the first time costs 0.5–2 ms per MB, page clearing
// included.)
struct ScanState {
  ScanState(int file, const ChunkPlan& chunk_plan, const ColumnRoles& asked_roles, const std::vector<int>& slots,
            ScannedColumns& columns_out)
      : fd(file), plan(chunk_plan), roles(asked_roles), slot(slots), columns(columns_out.names.size()),
        out(columns_out), batches(chunk_plan.chunks()) {}
  int fd;
  const ChunkPlan& plan;
  const ColumnRoles& roles;
  const std::vector<int>& slot;  // per header column
  std::size_t columns;           // asked for
  ScannedColumns& out;
  std::vector<Batch> batches;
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
  void append_ready() {
    for (; appended < plan.chunks() && batches[appended].done; ++appended) {
      Batch& b = batches[appended];
      if (b.fault.line_pos != static_cast<std::size_t>(-1)) return;  // reported after the join
      out.row_count += b.rows;
      for (std::size_t k = 0; k < columns; ++k) {
        if (roles.summarised[k]) {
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
  }
};

// One thread's parsing: one pass per line, a wanted cell read by from_chars
// straight from the buffer, which also finds its end; anything unusual
// (blanks, '+', a bad cell) goes through parse_number for the exact rules
// and message. Chunks are read with pread into a buffer of its own (no
// page faults on the file, no file pages in this process's memory).
class ChunkParser {
 public:
  explicit ChunkParser(ScanState& s) : s_(s), stage_(s.columns * stage_rows) {}

  // Takes chunks until none is left or a fault stops every thread. An index
  // once taken is always parsed, so every chunk before a faulty one is
  // parsed too and the first fault in file order is found.
  void run() {
    while (!s_.stop.load(std::memory_order_relaxed)) {
      const std::size_t i = s_.next_chunk.fetch_add(1);
      if (i >= s_.plan.chunks()) break;
      take_batch(i);
      const bool ok = parse_chunk(s_.plan.cut[i], s_.plan.cut[i + 1]);
      if (!ok) s_.stop = true;
      const std::lock_guard<std::mutex> guard(s_.lock);
      batch_->done = true;
      s_.append_ready();
    }
  }

 private:
  // Cells are staged per column and moved on in bulk: the parsing loop
  // then keeps its counters and pointers in registers (across the opaque
  // from_chars call, state reachable from memory is stored and reloaded
  // per cell: that was about half of the reading time).
  static constexpr std::size_t stage_rows = 1024;

  // Batch i, its buffers from the pool where there are spare ones.
  void take_batch(std::size_t i) {
    batch_ = &s_.batches[i];
    batch_->steps.resize(s_.columns);
    batch_->values.resize(s_.columns);
    {
      const std::lock_guard<std::mutex> guard(s_.lock);
      for (std::size_t k = 0; k < s_.columns; ++k)
        if (!s_.roles.summarised[k] && !s_.pool.empty()) {
          batch_->values[k] = std::move(s_.pool.back());
          s_.pool.pop_back();
        }
    }
    for (std::size_t k = 0; k < s_.columns; ++k)
      if (!s_.roles.summarised[k]) batch_->values[k].reserve(s_.plan.chunk_rows);
  }

  // Reads and parses bytes [from, to); false on a fault (in the batch) or
  // irregular text (for the streaming reader).
  bool parse_chunk(std::size_t from, std::size_t to) {
    if (!read_chunk(from, to)) return false;
    if (!plain_text(buf_.data(), buf_.size())) {
      s_.irregular = true;
      return false;
    }
    // A NUL byte anywhere, comment lines included, is binary data, as for
    // the streaming reader; the lines before it are parsed first, since an
    // earlier fault is the one to report.
    const char* const b = buf_.data();
    const auto* nul = static_cast<const char*>(std::memchr(b, '\0', buf_.size()));
    const char* stop_at = b + buf_.size();
    if (nul) {
      const auto* nl = static_cast<const char*>(::memrchr(b, '\n', static_cast<std::size_t>(nul - b)));
      stop_at = nl ? nl + 1 : b;
    }
    if (!parse(b, stop_at, from)) return false;
    if (nul) {
      const std::size_t pos = from + static_cast<std::size_t>(stop_at - b);
      batch_->fault = {pos, pos, "binary data (NUL byte): not a CSV text file", true};
      return false;
    }
    return true;
  }

  bool read_chunk(std::size_t from, std::size_t to) {
    buf_.resize(to - from);
    for (std::size_t got = 0; got < to - from;) {
      const ssize_t r = ::pread(s_.fd, buf_.data() + got, to - from - got, static_cast<off_t>(from + got));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) {
        batch_->fault = {from, from, std::string("cannot read: ") + (r < 0 ? std::strerror(errno) : "file shrank"), true};
        return false;
      }
      got += static_cast<std::size_t>(r);
    }
    return true;
  }

  // Moves `count` staged rows into the batch.
  void flush(std::size_t count) {
    batch_->rows += count;
    for (std::size_t k = 0; k < s_.columns; ++k) {
      const double* v = stage_.data() + k * stage_rows;
      if (s_.roles.summarised[k]) {
        StepSummary s = batch_->steps[k];
        for (std::size_t i = 0; i < count; ++i) s.add(v[i]);
        batch_->steps[k] = s;
      } else {
        batch_->values[k].insert(batch_->values[k].end(), v, v + count);
      }
    }
  }

  // The fault of a cell that parse_number refuses, as the streaming reader
  // words it.
  Fault bad_cell(std::size_t line_pos, std::size_t cell_pos, std::size_t field, std::string_view text,
                 NumberProblem problem) const {
    const std::string shown = printable(text);
    return {line_pos, cell_pos,
            fmt::format("column '{}': {}{}", s_.out.header[field],
                        problem == NumberProblem::empty ? std::string("cell ") : fmt::format("'{}' ", shown),
                        describe(problem))};
  }

  // Parses the whole lines of [p, end); `off` is the file offset of p.
  bool parse(const char* p, const char* const end, std::size_t off) {
    const char* const origin = p;
    auto at = [&](const char* q) { return off + static_cast<std::size_t>(q - origin); };
    double* const staged_values = stage_.data();
    const int* const slots = s_.slot.data();
    const std::size_t fields = s_.slot.size();
    const char* const may_miss = s_.roles.may_miss.data();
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
            batch_->fault = bad_cell(at(line), at(cell), field, text, n.problem);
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
        batch_->fault = {at(line), at(field > fields ? extra_cell : row_end), cell_count_problem(field, fields)};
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
  }

  ScanState& s_;
  std::vector<double> stage_;
  std::vector<char> buf_;
  Batch* batch_ = nullptr;
};

// The first fault in file order (batches are in file order), as
// "file:line[:column]: what".
void throw_first_fault(const std::string& path, int fd, const std::vector<Batch>& batches) {
  for (const Batch& b : batches) {
    const Fault& f = b.fault;
    if (f.line_pos == static_cast<std::size_t>(-1)) continue;
    const std::size_t line = line_number_of(fd, f.line_pos);
    if (f.whole_line) throw DataError(fmt::format("{}:{}: {}", path, line, f.what));
    throw DataError(fmt::format("{}:{}:{}: {}", path, line, f.cell_pos - f.line_pos + 1, f.what));
  }
}

}  // namespace

ScannedColumns scan_columns(const std::string& path, const std::vector<std::string>& names,
                            const ColumnScanOptions& options) {
  if (names.empty()) throw DataError(fmt::format("{}: no columns asked for", path));
  const ColumnRoles roles = column_roles(names, options);
  // A pipe or device is opened once, by the streaming reader: opening it
  // here as well took the data from the writer (adev read a FIFO twice).
  struct stat st {};
  if (path == "-" || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0)
    return scan_streaming(path, names, options, roles);
  const InputFile file(path);
  const int fd = file.fd();
  const std::size_t size = file.size();
  auto header = plain_header(path, options);
  if (!header) return scan_streaming(path, names, options, roles);
  ScannedColumns out;
  out.names = names;
  out.steps.resize(names.size());
  out.header = std::move(header->first);
  const std::size_t data_begin = offset_after_lines(fd, header->second, size);  // the line after the header
  const std::vector<int> slot = column_slots(path, out.header, names);
  const ChunkPlan plan = plan_chunks(fd, data_begin, size, options);
  out.values.resize(names.size());
  for (std::size_t k = 0; k < names.size(); ++k)
    if (!roles.summarised[k]) {
      std::vector<double>& v = out.values[k];
      v.reserve(plan.column_rows);
      huge_page_hint(v.data(), v.capacity() * sizeof(double));
    }
  ScanState state(fd, plan, roles, slot, out);
  {
    const auto work = [&state] { ChunkParser(state).run(); };
    std::vector<std::thread> pool_threads;
    for (unsigned t = 1; t < plan.threads; ++t) pool_threads.emplace_back(work);
    work();
    for (auto& th : pool_threads) th.join();
  }
  if (state.irregular) return scan_streaming(path, names, options, roles);
  throw_first_fault(path, fd, state.batches);
  for (std::size_t k = 0; k < names.size(); ++k)
    if (!roles.summarised[k]) out.values[k].reserve(out.row_count + options.reserve_extra);
  if (out.row_count == 0) throw DataError(fmt::format("{}: header only, no data rows", path));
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
  if (at.line) return DataError(fmt::format("{}:{}:{}: column '{}': {}", shown_path(path), at.line, at.col, column, what));
  return DataError(fmt::format("{}:{}: column '{}': {}", shown_path(path),
                               row < line_numbers.size() ? line_numbers[row] : 0, column, what));
}

}  // namespace resotherm::io
