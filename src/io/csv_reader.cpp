#include "resotherm/io/csv_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <unordered_set>

#include "resotherm/io/blanks.hpp"
#include "resotherm/io/column_list.hpp"
#include "resotherm/io/csv_fields.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::io {

namespace {
// A decimal comma as a point: one comma and no point, else unchanged (and
// then refused by parse_number).
std::string decimal_point(std::string_view text) {
  std::string s(text);
  const auto comma = s.find(',');
  if (comma != std::string::npos && s.find(',', comma + 1) == std::string::npos && s.find('.') == std::string::npos)
    s[comma] = '.';
  return s;
}
}  // namespace

// A file descriptor and a growable buffer of unread bytes.
struct CsvReader::Source {
  static constexpr std::size_t max_record_bytes = std::size_t{64} << 20;
  int fd = -1;
  bool own_fd = false;
  bool eof = false;
  std::vector<char> buf = std::vector<char>(1 << 16);  // grows to the longest record
  std::size_t begin = 0;  // first unread byte
  std::size_t end = 0;    // one past the last byte read
  std::size_t total = 0;  // bytes read so far
  std::size_t regular_size = 0;  // a regular file's size at open (0: not regular)

  ~Source() {
    if (own_fd && fd >= 0) ::close(fd);
  }
  // Reads more bytes behind the unread ones; false if nothing more came.
  // `line` (1-based) is the record being read, for the error.
  bool fill(const std::string& path, std::size_t line) {
    if (eof) return false;
    if (begin > 0) {
      std::memmove(buf.data(), buf.data() + begin, end - begin);
      end -= begin;
      begin = 0;
    }
    if (end == buf.size()) {
      // One record filled the buffer: past the cap, stop instead of growing
      // without bound (/dev/zero, a binary file, a pipe that never ends a line).
      if (buf.size() >= max_record_bytes)
        throw DataError(fmt::format("{}:{}:1: a line longer than {} MiB: not a CSV log", path, line, max_record_bytes >> 20));
      buf.resize(buf.size() * 2);
    }
    for (;;) {
      ssize_t n = ::read(fd, buf.data() + end, buf.size() - end);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw DataError(fmt::format("{}: cannot read: {}", path, std::strerror(errno)));
      if (n == 0) {
        eof = true;
        // Cut short while read: what was read is not the file.
        if (total < regular_size)
          throw DataError(fmt::format("{}: shrank while being read ({} of {} bytes)", path, total, regular_size));
        return false;
      }
      end += static_cast<std::size_t>(n);
      total += static_cast<std::size_t>(n);
      return true;
    }
  }
};

CsvReader::CsvReader(const std::string& path, const CsvOptions& options)
    : source_(std::make_unique<Source>()), display_path_(shown_path(path)) {
  if (path == "-") {
    source_->fd = STDIN_FILENO;
  } else {
    source_->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (source_->fd < 0) throw DataError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
    source_->own_fd = true;
    struct stat st {};
    if (::fstat(source_->fd, &st) == 0 && S_ISREG(st.st_mode)) source_->regular_size = static_cast<std::size_t>(st.st_size);
  }
  if (options.delimiter != 0) {
    if (options.delimiter == '"' || options.delimiter == '\n' || options.delimiter == '\r' || options.delimiter == '#')
      throw DataError(fmt::format("{}: the delimiter cannot be a quote, '#' or a line break", display_path_));
    delimiter_ = options.delimiter;
    forced_ = true;
  }
  // A UTF-8 byte order mark (Excel's "CSV UTF-8") is not part of the first name.
  Source& s = *source_;
  while (s.end - s.begin < 3 && s.fill(display_path_, 1)) {
  }
  if (s.end - s.begin >= 3 && std::memcmp(s.buf.data() + s.begin, "\xEF\xBB\xBF", 3) == 0) s.begin += 3;
  bool first = true;
  for (;;) {
    if (!read_line()) throw DataError(fmt::format("{}: empty file: no header row", display_path_));
    // Excel's `sep=;` first line names the delimiter.
    if (first && line_.size() == 5 && line_.substr(0, 4) == "sep=" && line_[4] != '"') {
      if (!forced_) delimiter_ = line_[4];
      forced_ = true;
      first = false;
      continue;
    }
    break;
  }
  if (!forced_) detect_delimiter();
  split();
  header_.reserve(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const std::string_view name = trim_blanks(cells_[i]);
    if (name.empty()) fail(i, "header has an empty column name");
    header_.emplace_back(name);
  }
  // Once the header is in place, fail() names columns; check duplicates
  // (by hash: pairwise, 160 000 columns took 15 s).
  std::unordered_set<std::string_view> seen;
  seen.reserve(header_.size());
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (!seen.insert(header_[i]).second) fail(i, "duplicate column name");
}

// The most frequent of ',', ';' and tab outside quotes in the header line
// (ties in that order; none: ',').
void CsvReader::detect_delimiter() {
  std::size_t comma = 0, semicolon = 0, tab = 0;
  bool quoted = false;
  for (char c : line_) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    comma += c == ',';
    semicolon += c == ';';
    tab += c == '\t';
  }
  delimiter_ = ',';
  if (semicolon > comma && semicolon >= tab) delimiter_ = ';';
  if (tab > comma && tab > semicolon) delimiter_ = '\t';
}

CsvReader::~CsvReader() = default;

bool CsvReader::has_column(std::string_view name) const noexcept {
  return std::find(header_.begin(), header_.end(), name) != header_.end();
}

std::size_t CsvReader::column(std::string_view name) const {
  auto it = std::find(header_.begin(), header_.end(), name);
  if (it != header_.end()) return static_cast<std::size_t>(it - header_.begin());
  throw DataError(
      fmt::format("{}: no column '{}' (columns: {})", display_path_, printable(name, 64), column_list(header_)));
}

bool CsvReader::read_line() {
  Source& s = *source_;
  for (;;) {
    const char* base = s.buf.data();
    const char* const p = base + s.begin;
    const char* const e = base + s.end;
    std::size_t stop = 0, next = 0, breaks = 0;  // breaks: line ends inside quotes
    bool found = false;
    // Fast path: a LF within the next 4 KiB, no quote and no other CR
    // before it (the CR of a CRLF is stripped below).
    const auto window = static_cast<std::size_t>(std::min<std::ptrdiff_t>(e - p, 4096));
    if (const auto* nl = static_cast<const char*>(std::memchr(p, '\n', window))) {
      const auto len = static_cast<std::size_t>(nl - p);
      if (std::memchr(p, '"', len) == nullptr && (len < 2 || std::memchr(p, '\r', len - 1) == nullptr)) {
        stop = static_cast<std::size_t>(nl - base);
        next = stop + 1;
        found = true;
        any_quote_ = false;
      }
    }
    if (!found) {
      // Byte by byte: quotes (not in a comment line), CR-only line ends.
      const bool comment = p < e && *p == '#';
      bool quoted = false, quote_seen = false, need_more = false;
      const char* q = p;
      for (; q < e; ++q) {
        const char c = *q;
        if (c == '"' && !comment) {
          quoted = !quoted;
          quote_seen = true;
        } else if (c == '\n' || c == '\r') {
          if (c == '\r' && q + 1 == e && !s.eof) {  // a LF may follow
            need_more = true;
            break;
          }
          if (!quoted) break;
          if (c == '\n' || q + 1 == e || q[1] != '\n') ++breaks;
        }
      }
      // More bytes, then scan again (fill() may move the buffer, even when
      // it finds the end of the file).
      if ((need_more || q == e) && !s.eof) {
        s.fill(display_path_, physical_ + 1);
        continue;
      }
      if (p == e) return false;
      if (q == e) {
        stop = s.end;  // last line without an end of line
        next = s.end;
      } else {
        stop = static_cast<std::size_t>(q - base);
        next = stop + 1;
        if (*q == '\r') {
          if (q + 1 < e && q[1] == '\n') {
            ++next;
          } else {
            irregular_ = true;  // a CR-only line end
          }
        }
      }
      if (breaks > 0) irregular_ = true;
      any_quote_ = quote_seen;
    }
    base = s.buf.data();
    line_number_ = physical_ + 1;
    physical_ += 1 + breaks;
    std::size_t len = stop - s.begin;
    if (len > 0 && base[s.begin + len - 1] == '\r') --len;
    line_ = std::string_view(base + s.begin, len);
    s.begin = next;
    if (std::memchr(line_.data(), '\0', line_.size()) != nullptr)
      throw DataError(fmt::format("{}:{}: binary data (NUL byte): not a CSV text file", display_path_, line_number_));
    if (line_.empty() || line_.front() == '#') continue;
    return true;
  }
}

void CsvReader::split() {
  cells_.clear();
  cell_pos_.clear();
  const char d = delimiter_;
  if (!any_quote_) {
    std::size_t start = 0;
    for (;;) {
      cell_pos_.push_back(start);
      const std::size_t at = line_.find(d, start);
      if (at == std::string_view::npos) {
        cells_.push_back(line_.substr(start));
        return;
      }
      cells_.push_back(line_.substr(start, at - start));
      start = at + 1;
    }
  }
  // Quoted cells' text is stored first, then the views taken (storage
  // that grows would move the text under earlier views).
  const CsvFieldSplit split = split_csv_fields(line_, d);
  if (split.problem != CsvFieldProblem::none) {
    const std::string at = where(split.problem_at);
    if (split.problem == CsvFieldProblem::text_after_quote)
      throw DataError(fmt::format("{}: text after the closing quote of a cell", at));
    cell_pos_.push_back(split.problem_at);
    cells_.push_back(line_.substr(split.problem_at));
    throw DataError(fmt::format("{}: a quoted cell has no closing quote", at));
  }
  std::size_t quoted = 0;
  for (const CsvField& f : split.fields) quoted += f.quoted;
  if (unquoted_.size() < quoted) unquoted_.resize(quoted);
  std::size_t k = 0;
  for (const CsvField& f : split.fields) {
    cell_pos_.push_back(f.pos);
    if (f.quoted) {
      unquoted_[k].clear();  // its capacity kept from line to line
      append_field_text(unquoted_[k++], line_, f);
    }
    cells_.push_back(f.quoted ? std::string_view{} : line_.substr(f.begin, f.end - f.begin));
  }
  k = 0;
  for (std::size_t c = 0; c < split.fields.size(); ++c)
    if (split.fields[c].quoted) cells_[c] = unquoted_[k++];
}

void CsvReader::append_plain(std::string& out) const {
  if (delimiter_ == ',' && !any_quote_) {
    out.append(line_);
    return;
  }
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (i > 0) out += ',';
    std::string_view cell = cells_[i];
    if (delimiter_ == ';' && cell.find(',') != std::string_view::npos) {
      // A decimal comma: the number in shortest round-trip form.
      const ParsedNumber p = parse_number(decimal_point(cell));
      if (p.problem == NumberProblem::none) {
        append_number(out, p.value);
        continue;
      }
    }
    if (cell.find_first_of(",\"\r\n") == std::string_view::npos && (cell.empty() || cell.front() != '#' || i > 0)) {
      out.append(cell);
      continue;
    }
    out += '"';
    for (char c : cell) {
      if (c == '"') out += '"';
      out += c;
    }
    out += '"';
  }
}

bool CsvReader::next() {
  if (!read_line()) return false;
  split();
  if (cells_.size() != header_.size()) {
    // At the first cell too many, or where the missing ones would start.
    const std::size_t pos = cells_.size() > header_.size() ? cell_pos_[header_.size()] : line_.size();
    throw DataError(fmt::format("{}: {}", where(pos), cell_count_problem(cells_.size(), header_.size())));
  }
  return true;
}

double CsvReader::number(std::size_t index) const {
  // With ';' as delimiter, "1,5" is 1.5 (spreadsheets of many locales).
  const std::string_view text = cells_[index];
  ParsedNumber p = delimiter_ == ';' && text.find(',') != std::string_view::npos ? parse_number(decimal_point(text))
                                                                                  : parse_number(text);
  if (p.problem != NumberProblem::none) {
    std::string what;
    if (p.problem == NumberProblem::empty) {
      what = "cell";
    } else {
      what.append("'").append(printable(cells_[index])).append("'");
    }
    what.append(" ").append(describe(p.problem));
    fail(index, what);
  }
  return p.value;
}

CellPosition CsvReader::position_of(std::size_t pos) const {
  // A record with line breaks inside quotes spans lines: count them.
  std::size_t line = line_number_, start = 0;
  for (std::size_t i = 0; i < pos && i < line_.size(); ++i)
    if (line_[i] == '\n' || (line_[i] == '\r' && (i + 1 == line_.size() || line_[i + 1] != '\n'))) {
      ++line;
      start = i + 1;
    }
  return {line, pos - start + 1};
}

CellPosition CsvReader::position(std::size_t index) const {
  return position_of(index < cell_pos_.size() ? cell_pos_[index] : 0);
}

std::string CsvReader::where(std::size_t pos) const {
  const CellPosition p = position_of(pos);
  return fmt::format("{}:{}:{}", display_path_, p.line, p.col);
}

DataError CsvReader::error(std::size_t index, std::string_view what) const {
  std::string name = index < header_.size() ? fmt::format(" column '{}':", header_[index]) : "";
  return DataError(fmt::format("{}:{} {}", where(index < cell_pos_.size() ? cell_pos_[index] : 0), name, what));
}

std::string cell_count_problem(std::size_t cells, std::size_t header_cells) {
  return fmt::format("row has {} {}, the header has {}", cells, cells == 1 ? "cell" : "cells", header_cells);
}

char delimiter_option(std::string_view text) {
  if (text.empty()) return 0;
  if (text == "tab" || text == "\\t" || text == "\t") return '\t';
  if (text == "," || text == ";" || text == "|") return text[0];
  throw RequestError(fmt::format("--delimiter must be ',', ';', 'tab' or '|', not '{}'", printable(text)));
}

const char* column_name_problem(std::string_view name) noexcept {
  if (name.empty()) return "a column name cannot be empty";
  if (name.find_first_of(",;\t\"") != std::string_view::npos) return "a column name cannot hold a comma, semicolon, tab or quote";
  if (name.find_first_of("\r\n") != std::string_view::npos) return "a column name cannot hold a line break";
  if (name.front() == ' ' || name.back() == ' ' || name.front() == '#') return "a column name cannot start with '#' or a blank, nor end with a blank";
  for (char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "a column name cannot hold control characters";
  return nullptr;
}

}  // namespace resotherm::io
