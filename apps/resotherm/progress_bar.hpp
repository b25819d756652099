#pragma once
// A progress bar on stderr for work that takes more than a moment:
//   reading run.csv  [#########.........]  48%  212 MB/s  1.9 s left
// Drawn only when stderr is a terminal, only after the work has run for
// `delay_s`, and at most ten times a second; silent otherwise. Never writes
// to stdout, so JSON on stdout stays clean.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace resotherm::app {

class ProgressBar {
 public:
  // total: units of work expected (bytes, samples); unit: how to show the
  // rate ("B" is shown as MB/s, anything else as k<unit>/s).
  ProgressBar(std::string label, std::uint64_t total, std::string unit = "B", double delay_s = 1.0);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Reports `done` units so far; cheap enough to call per row.
  void update(std::uint64_t done) {
    if (enabled_ && (++calls_ & 1023u) == 0) draw(done, false);
  }
  // Clears the line (if one was drawn).
  void finish();

  // Whether bars are drawn at all (stderr is a terminal).
  static bool stderr_is_terminal();
  // The text of the bar, for tests: width in characters of the bar itself.
  static std::string format(const std::string& label, std::uint64_t done, std::uint64_t total,
                            double elapsed_s, const std::string& unit, int width = 24);

 private:
  void draw(std::uint64_t done, bool force);
  std::string label_;
  std::uint64_t total_;
  std::string unit_;
  double delay_s_;
  bool enabled_;
  bool drawn_ = false;
  std::uint32_t calls_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// A progress callback for the workflow layer (label, done, total): draws a
// ProgressBar from the first call and clears it when done reaches total.
std::function<void(const std::string&, std::uint64_t, std::uint64_t)> progress_reporter();

}  // namespace resotherm::app
