#pragma once
// An output that appears only on success: written to a temporary file beside
// the target (created with O_EXCL under a random name, so a planted file or
// symlink is never followed) and renamed over it by commit(). Destroyed
// without commit(), or on SIGINT/SIGTERM/SIGHUP, it removes the temporary
// and leaves any existing file untouched. An existing file keeps its mode
// (and owner, where allowed); one with several hard links is refused, since
// the rename would split them. "-", /dev/stdout, /dev/stderr, /dev/fd/N and
// any existing file that is not a regular file (FIFO, character device such
// as /dev/null or /dev/full) are written directly, in place. Every write,
// and the final flush, is checked: a full disk is a DataError.
#include <vector>
#include <string>
#include <string_view>

namespace resotherm::io {

class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  // Writes the buffer when it has grown past a threshold (bounded memory).
  std::string& buffer() noexcept { return buffer_; }
  void flush_if_large();
  void commit();

  const std::string& path() const noexcept { return path_; }
  // True when written in place (stdout, a device, a FIFO): not atomic.
  bool direct() const noexcept { return temp_path_.empty(); }

 private:
  void flush();
  std::string path_;
  std::string target_;     // where the rename lands (symlinks resolved)
  std::string temp_path_;  // empty when written directly
  int fd_ = -1;
  bool own_fd_ = false;
  int slot_ = -1;  // signal-cleanup registry slot of temp_path_
  std::string buffer_;
  bool committed_ = false;
};

// Writes a whole text file atomically (the OutputFile rules).
void write_text_file(const std::string& path, std::string_view text);

// A DataError if `output` is the same file (device and inode) as one of the
// inputs: writing it would destroy the input ("--input X --out X"; an input
// "-" is whatever stdin is: "--input - --out X < X"). An output that does
// not exist yet, "" and "-" never match.
void check_output_not_input(const std::string& output, const std::vector<std::string>& inputs);

// Flushes and checks stdout (a full disk, a closed pipe): a DataError if any
// of what was printed is lost. Called by the app before it exits 0.
void finish_stdout();

}  // namespace resotherm::io
