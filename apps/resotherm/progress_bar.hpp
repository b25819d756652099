#pragma once
// A progress bar on stderr for work that takes more than a moment:
//   reading run.csv  [#########.........]  48%  212 MB/s  1.9 s left
//   batch  [#########.........]  48%  12/25 units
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
  // total: units of work expected; unit "B" shows the rate in MB/s and the
  // time left, any other unit "done/total unit".
  ProgressBar(std::string label, std::uint64_t total, std::string unit = "B", double delay_s = 1.0);
  ~ProgressBar() { clear(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Reports `done` units so far; cheap enough to call per row.
  void update(std::uint64_t done) {
    if (enabled_ && (++calls_ & 1023u) == 0) draw(done, false);
  }
  // Draws now (after the delay), and erases the line (if one is drawn).
  void draw(std::uint64_t done, bool force = true);
  void clear();

 private:
  std::string text(std::uint64_t done, double elapsed_s) const;
  std::string label_, unit_;
  std::uint64_t total_;
  double delay_s_;
  bool enabled_;
  bool drawn_ = false;
  std::uint32_t calls_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

// A progress callback for the workflow layer (label, done, total): draws a
// ProgressBar from the first call and clears it when done reaches total.
std::function<void(const std::string&, std::uint64_t, std::uint64_t)> progress_reporter();

}  // namespace resotherm::app
