#include "resotherm/io/output_file.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>

#include "resotherm/io/data_error.hpp"

namespace resotherm::io {

namespace {
constexpr std::size_t flush_threshold = 1 << 20;

// Temporaries to remove if a signal ends the process: a fixed-size table the
// handler can walk without allocating or locking (async-signal-safe: only
// atomics, unlink, sigaction and raise). A slot is free (0), being filled
// (1) or holds a path (2).
constexpr int temp_slots = 32;
struct TempSlot {
  std::atomic<int> state{0};
  char path[PATH_MAX + 1] = {};
};
TempSlot g_temps[temp_slots];
const int g_signals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_temporaries(int sig) {
  for (TempSlot& s : g_temps)
    if (s.state.load() == 2) ::unlink(s.path);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);  // die of the signal, as without the handler
}

// Installed once, and only where the signal would kill the process (an
// ignored SIGHUP under nohup stays ignored; a handler of the host stays).
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : g_signals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL || (old.sa_flags & SA_SIGINFO)) continue;
      struct sigaction act {};
      act.sa_handler = remove_temporaries;
      sigemptyset(&act.sa_mask);
      for (int other : g_signals) sigaddset(&act.sa_mask, other);
      ::sigaction(sig, &act, nullptr);
    }
  });
}

int register_temp(const std::string& path) {
  if (path.size() > PATH_MAX) return -1;
  install_handlers();
  for (int i = 0; i < temp_slots; ++i) {
    int expected = 0;
    if (g_temps[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_temps[i].path, path.c_str(), path.size() + 1);
      g_temps[i].state.store(2);
      return i;
    }
  }
  return -1;  // table full: the destructor still removes it
}

void unregister_temp(int slot) {
  if (slot >= 0) g_temps[slot].state.store(0);
}

std::string error_text(int err) { return std::strerror(err); }

// "/dev/stdout", "/dev/fd/3", "/proc/self/fd/3": the descriptor, else -1.
int named_descriptor(const std::string& path) {
  if (path == "/dev/stdout") return STDOUT_FILENO;
  if (path == "/dev/stderr") return STDERR_FILENO;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::size_t n = std::strlen(prefix);
    if (path.compare(0, n, prefix) == 0 && path.size() > n && path.size() < n + 6 &&
        path.find_first_not_of("0123456789", n) == std::string::npos)
      return std::atoi(path.c_str() + n);
  }
  return -1;
}

std::string random_suffix() {
  unsigned char bytes[8];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t r = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  if (got < sizeof bytes) {  // no getrandom: still unpredictable enough with O_EXCL
    const auto mix = reinterpret_cast<std::uintptr_t>(&got) ^ static_cast<std::uintptr_t>(::getpid()) ^
                     static_cast<std::uintptr_t>(std::clock());
    std::memcpy(bytes, &mix, sizeof bytes);
  }
  static const char hex[] = "0123456789abcdef";
  std::string s;
  for (unsigned char b : bytes) {
    s += hex[b >> 4];
    s += hex[b & 15];
  }
  return s;
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t r = ::write(fd, data, size);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return false;
    if (r == 0) {
      errno = EIO;
      return false;
    }
    data += r;
    size -= static_cast<std::size_t>(r);
  }
  return true;
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  buffer_.reserve(flush_threshold + 4096);
  if (path_.empty()) throw DataError("output: empty file name");
  const int named = path_ == "-" ? STDOUT_FILENO : named_descriptor(path_);
  if (named >= 0) {
    fd_ = named;
    return;
  }
  // A symlink is followed to its target, so the link itself stays.
  target_ = path_;
  struct stat lst {};
  if (::lstat(path_.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    char resolved[PATH_MAX];
    if (::realpath(path_.c_str(), resolved) == nullptr)  // a loop or a dangling link: not replaced by a file
      throw DataError(
          fmt::format("{}: cannot write: the symbolic link does not resolve ({})", path_, error_text(errno)));
    target_ = resolved;
  }
  struct stat st {};
  const bool exists = ::stat(target_.c_str(), &st) == 0;
  const bool special = exists && !S_ISREG(st.st_mode);
  if (exists && S_ISDIR(st.st_mode)) throw DataError(fmt::format("{}: cannot write: is a directory", path_));
  if (special) {
    // A device or FIFO is written in place: renaming over it would replace
    // the node by a regular file.
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd_ < 0) throw DataError(fmt::format("{}: cannot write: {}", path_, error_text(errno)));
    own_fd_ = true;
    return;
  }
  if (exists && st.st_nlink > 1)
    throw DataError(fmt::format("{}: has {} hard links; replacing it would split them (write to another name, or remove "
                                "the other links)",
                                path_, st.st_nlink));
  // Same directory as the target, so the rename cannot cross file systems.
  const auto slash = target_.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : target_.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? target_ : target_.substr(slash + 1);
  // "." + name + ".tmp-" + 16 hex digits adds 22 bytes: a name of up to
  // NAME_MAX (255) bytes is cut short in its temporary one (the random part
  // keeps that unique).
  const std::string stem = base.substr(0, std::min<std::size_t>(base.size(), NAME_MAX - 22));
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    temp_path_ = dir + "." + stem + ".tmp-" + random_suffix();
    fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) break;
  }
  if (fd_ < 0) {
    const int err = errno;
    temp_path_.clear();
    throw DataError(fmt::format("{}: cannot write: {}", path_, error_text(err)));
  }
  own_fd_ = true;
  slot_ = register_temp(temp_path_);
  if (exists) {  // keep the mode and, where permitted, the owner
    if (::fchown(fd_, st.st_uid, st.st_gid) != 0) (void)::fchown(fd_, static_cast<uid_t>(-1), st.st_gid);
    (void)::fchmod(fd_, st.st_mode & 07777);
  }
}

OutputFile::~OutputFile() {
  if (own_fd_ && fd_ >= 0) ::close(fd_);
  if (!temp_path_.empty() && !committed_) ::unlink(temp_path_.c_str());
  unregister_temp(slot_);
}

void OutputFile::write(std::string_view text) {
  buffer_.append(text);
  flush_if_large();
}

void OutputFile::flush_if_large() {
  if (buffer_.size() >= flush_threshold) flush();
}

void OutputFile::flush() {
  if (fd_ == STDOUT_FILENO && std::fflush(stdout) != 0)  // what was printed comes first
    throw DataError(fmt::format("{}: write failed: {}", path_, error_text(errno)));
  if (fd_ < 0) throw DataError(fmt::format("{}: write after commit", path_));
  if (!buffer_.empty() && !write_all(fd_, buffer_.data(), buffer_.size()))
    throw DataError(
        fmt::format("{}: write failed: {}", (path_ == "-" ? std::string("stdout") : path_), error_text(errno)));
  buffer_.clear();
}

void OutputFile::commit() {
  flush();
  if (temp_path_.empty()) {
    if (own_fd_) {
      const int rc = ::close(fd_);
      fd_ = -1;
      if (rc != 0 && errno != EINTR) throw DataError(fmt::format("{}: write failed: {}", path_, error_text(errno)));
    }
    committed_ = true;
    return;
  }
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0 && errno != EINTR) throw DataError(fmt::format("{}: write failed: {}", path_, error_text(errno)));
  if (std::rename(temp_path_.c_str(), target_.c_str()) != 0)
    throw DataError(fmt::format("{}: cannot replace: {}", path_, error_text(errno)));
  committed_ = true;
}

void write_text_file(const std::string& path, std::string_view text) {
  OutputFile out(path);
  out.write(text);
  out.commit();
}

void check_output_not_input(const std::string& output, const std::vector<std::string>& inputs) {
  if (output.empty() || output == "-") return;
  struct stat out {};
  if (::stat(output.c_str(), &out) != 0) return;
  if (!S_ISREG(out.st_mode)) return;  // a device or FIFO is no input file to lose
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    struct stat in {};
    // "-": whatever stdin is (`--input - --out X < X`).
    const bool found = input == "-" ? ::fstat(STDIN_FILENO, &in) == 0 : ::stat(input.c_str(), &in) == 0;
    if (found && S_ISREG(in.st_mode) && in.st_dev == out.st_dev && in.st_ino == out.st_ino)
      throw DataError(fmt::format("{}: is the input {}; writing it would destroy the input (choose another output)",
                                  output, (input == "-" ? std::string("(stdin)") : input)));
  }
}

void finish_stdout() {
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout);
  if (failed) throw DataError(fmt::format("stdout: write failed: {}", error_text(errno ? errno : EIO)));
}

}  // namespace resotherm::io
