#include "progress_bar.hpp"

#include <memory>

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace resotherm::app {

bool ProgressBar::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, std::uint64_t total, std::string unit, double delay_s)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      delay_s_(delay_s),
      enabled_(stderr_is_terminal()),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

std::string ProgressBar::format(const std::string& label, std::uint64_t done, std::uint64_t total, double elapsed_s,
                                const std::string& unit, int width) {
  const double fraction = total ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total)) : 0.0;
  const int filled = static_cast<int>(fraction * width + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const std::string rate_text =
      unit == "B" ? fmt::format("{:.0f} MB/s", rate / 1e6) : fmt::format("{:.0f} k{}/s", rate / 1e3, unit);
  std::string left = "--";
  if (rate > 0 && total >= done) left = fmt::format("{:.1f} s left", static_cast<double>(total - done) / rate);
  return fmt::format("{}  [{}] {:3.0f}%  {}  {}", label, bar, fraction * 100.0, rate_text, left);
}

void ProgressBar::draw(std::uint64_t done, bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < delay_s_) return;
  if (!force && std::chrono::duration<double>(now - last_draw_).count() < 0.1) return;
  last_draw_ = now;
  drawn_ = true;
  fmt::print(stderr, "\r{}\x1b[K", format(label_, done, total_, elapsed, unit_));
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (drawn_) {
    fmt::print(stderr, "\r\x1b[K");
    std::fflush(stderr);
    drawn_ = false;
  }
  enabled_ = false;
}

std::function<void(const std::string&, std::uint64_t, std::uint64_t)> progress_reporter() {
  auto bar = std::make_shared<std::unique_ptr<ProgressBar>>();
  return [bar](const std::string& label, std::uint64_t done, std::uint64_t total) {
    if (!*bar) *bar = std::make_unique<ProgressBar>(label, total);
    if (done < total) {
      (*bar)->update(done);
    } else {
      (*bar)->finish();
      bar->reset();
    }
  };
}

}  // namespace resotherm::app
