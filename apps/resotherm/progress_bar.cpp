#include "progress_bar.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "resotherm/text/escape.hpp"

namespace resotherm::app {

ProgressBar::ProgressBar(std::string label, std::uint64_t total, std::string unit, double delay_s)
    : label_(text::terminal(label)),  // a file name: no escape sequence reaches the terminal
      unit_(std::move(unit)),
      total_(total),
      delay_s_(delay_s),
      enabled_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

std::string ProgressBar::text(std::uint64_t done, double elapsed_s) const {
  constexpr int width = 24;
  const double fraction = total_ ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total_)) : 0.0;
  const int filled = static_cast<int>(fraction * width + 0.5);
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  std::string out = fmt::format("{}  [{}] {:3.0f}%  ", label_, bar, fraction * 100.0);
  if (unit_ != "B") return out + fmt::format("{}/{} {}", done, total_, unit_);
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  out += fmt::format("{:.0f} MB/s  ", rate / 1e6);
  if (rate > 0 && total_ >= done) return out + fmt::format("{:.1f} s left", static_cast<double>(total_ - done) / rate);
  return out + "--";
}

void ProgressBar::draw(std::uint64_t done, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < delay_s_) return;
  if (!force && std::chrono::duration<double>(now - last_draw_).count() < 0.1) return;
  last_draw_ = now;
  drawn_ = true;
  fmt::print(stderr, "\r{}\x1b[K", text(done, elapsed));
  std::fflush(stderr);
}

void ProgressBar::clear() {
  if (!drawn_) return;
  fmt::print(stderr, "\r\x1b[K");
  std::fflush(stderr);
  drawn_ = false;
}

std::function<void(const std::string&, std::uint64_t, std::uint64_t)> progress_reporter() {
  auto bar = std::make_shared<std::unique_ptr<ProgressBar>>();
  return [bar](const std::string& label, std::uint64_t done, std::uint64_t total) {
    if (!*bar) *bar = std::make_unique<ProgressBar>(label, total);
    if (done < total) {
      (*bar)->update(done);
    } else {
      bar->reset();  // (clears the line)
    }
  };
}

}  // namespace resotherm::app
