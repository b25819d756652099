#include "resotherm/calib/plateau_detection.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

namespace resotherm::calib {

namespace {

struct Window {
  std::size_t first = 0, last = 0;  // samples [first, last)
  double start_s = 0.0, end_s = 0.0;
  double chamber_rate_c_per_s = 0.0;
  double freq_rate_hz_per_s = 0.0;
  bool held = false;
};

struct MeanSd {
  double mean = 0.0, sd = 0.0;
};

// Two-pass mean and SD (n − 1) of v[first, last).
MeanSd mean_sd(std::span<const double> v, std::size_t first, std::size_t last) {
  const auto n = static_cast<double>(last - first);
  double sum = 0.0;
  for (std::size_t i = first; i < last; ++i) sum += v[i];
  const double mean = sum / n;
  double ss = 0.0;
  for (std::size_t i = first; i < last; ++i) ss += (v[i] - mean) * (v[i] - mean);
  return {mean, last - first > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0};
}

// Least-squares slope of y against t over [first, last), centred (no
// cancellation on large times or a 4 kHz offset).
double slope(std::span<const double> t, std::span<const double> y, std::size_t first, std::size_t last) {
  const MeanSd mt = mean_sd(t, first, last);
  const MeanSd my = mean_sd(y, first, last);
  double sty = 0.0, stt = 0.0;
  for (std::size_t i = first; i < last; ++i) {
    const double dt = t[i] - mt.mean;
    sty += dt * (y[i] - my.mean);
    stt += dt * dt;
  }
  return stt > 0.0 ? sty / stt : 0.0;
}

std::size_t index_at(std::span<const double> t, double time_s) {
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), time_s) - t.begin());
}

std::vector<Window> make_windows(const ChamberSeries& s, const PlateauOptions& o) {
  std::vector<Window> windows;
  const double t0 = s.time_s.front(), t_end = s.time_s.back();
  const double stride_s = o.window_s / 4.0;
  for (std::size_t j = 0;; ++j) {
    Window w;
    w.start_s = t0 + static_cast<double>(j) * stride_s;
    w.end_s = w.start_s + o.window_s;
    if (w.end_s > t_end + stride_s) break;
    w.first = index_at(s.time_s, w.start_s);
    w.last = index_at(s.time_s, w.end_s);
    if (w.last - w.first >= std::max<std::size_t>(o.min_window_samples, 3)) {
      w.chamber_rate_c_per_s = slope(s.time_s, s.chamber_temp_c, w.first, w.last);
      w.freq_rate_hz_per_s = slope(s.time_s, s.freq_hz, w.first, w.last);
      w.held = std::abs(w.chamber_rate_c_per_s) * 60.0 <= o.max_chamber_rate_c_per_min;
    }
    windows.push_back(w);
  }
  return windows;
}

struct Hold {
  std::size_t first_window = 0, last_window = 0;  // inclusive
};

std::vector<Hold> find_holds(const std::vector<Window>& windows) {
  std::vector<Hold> holds;
  for (std::size_t j = 0; j < windows.size(); ++j) {
    if (!windows[j].held) continue;
    if (!holds.empty() && holds.back().last_window + 1 == j)
      holds.back().last_window = j;
    else
      holds.push_back({j, j});
  }
  return holds;
}

// Least-squares slope of hold-mean frequency on hold-mean chamber temperature.
double rough_k(const std::vector<Plateau>& holds) {
  std::vector<double> t, f;
  for (const auto& h : holds) {
    t.push_back(h.chamber_temp_c);
    f.push_back(h.freq_hz);
  }
  return t.size() >= 2 ? slope(t, f, 0, t.size()) : 0.0;
}

std::size_t count_distinct(std::vector<double> temps_c, double distinct_c) {
  std::sort(temps_c.begin(), temps_c.end());
  std::size_t n = 0;
  for (std::size_t i = 0; i < temps_c.size(); ++i)
    if (i == 0 || temps_c[i] - temps_c[i - 1] >= distinct_c) ++n;
  return n;
}

void fill_stats(const ChamberSeries& s, std::size_t first, std::size_t last, Plateau& p) {
  p.first = first;
  p.samples = last - first;
  p.start_s = s.time_s[first];
  p.end_s = s.time_s[last - 1];
  const MeanSd c = mean_sd(s.chamber_temp_c, first, last);
  const MeanSd f = mean_sd(s.freq_hz, first, last);
  const MeanSd r = mean_sd(s.rate, first, last);
  p.chamber_temp_c = c.mean;
  p.chamber_temp_sd_c = c.sd;
  p.freq_hz = f.mean;
  p.freq_sd_hz = f.sd;
  p.rate = r.mean;
  p.rate_sd = r.sd;
}

// The settled tail of one hold; marks it used or says why not.
void settle(const ChamberSeries& s, const std::vector<Window>& windows, const Hold& hold,
            double k_rough, const PlateauOptions& o, Plateau& p) {
  const double limit_hz_per_s = o.max_temp_rate_c_per_min / 60.0 * std::abs(k_rough);
  // The last run of settled windows in the hold.
  std::size_t end_w = hold.last_window + 1, begin_w = end_w;
  double slowest_c_per_min = INFINITY;
  for (std::size_t j = hold.last_window + 1; j-- > hold.first_window;) {
    const double rate_c_per_min = std::abs(windows[j].freq_rate_hz_per_s / k_rough) * 60.0;
    slowest_c_per_min = std::min(slowest_c_per_min, rate_c_per_min);
    const bool settled = std::abs(windows[j].freq_rate_hz_per_s) <= limit_hz_per_s;
    if (settled) {
      if (begin_w == end_w) end_w = j + 1;  // first settled window from the end
      begin_w = j;
    } else if (begin_w != end_w) {
      break;
    }
  }
  if (begin_w == end_w) {
    p.note = fmt::format("never settled: the frequency still moved {:.3g} °C/min at best (limit {:.3g})",
                         slowest_c_per_min, o.max_temp_rate_c_per_min);
    return;
  }
  const double start_s = windows[begin_w].start_s;
  const double end_s = std::min(windows[end_w - 1].end_s, s.time_s.back());
  const double settled_s = end_s - start_s;
  if (settled_s < o.min_settled_s) {
    p.note = fmt::format("settled for {:.0f} s only (at least {:.0f} s needed)", settled_s, o.min_settled_s);
    return;
  }
  const double tail_start_s = end_s - o.tail_fraction * settled_s;
  const std::size_t first = index_at(s.time_s, tail_start_s);
  const std::size_t last = std::min(index_at(s.time_s, end_s) + 1, s.time_s.size());
  if (last - first < std::max<std::size_t>(o.min_window_samples, 3)) {
    p.note = fmt::format("settled tail holds {} samples only", last - first);
    return;
  }
  fill_stats(s, first, last, p);
  p.max_temp_rate_c_per_min = std::abs(slope(s.time_s, s.freq_hz, first, last) / k_rough) * 60.0;
  p.used = true;
  p.settled = true;
}

// Fallback for a hold that never settled: its last max(min_settled_s, ¼ hold).
void use_unsettled(const ChamberSeries& s, double k_rough, const PlateauOptions& o, Plateau& p) {
  const double length_s = std::max(o.min_settled_s, 0.25 * (p.hold_end_s - p.hold_start_s));
  const std::size_t first = index_at(s.time_s, std::max(p.hold_start_s, p.hold_end_s - length_s));
  const std::size_t last = std::min(index_at(s.time_s, p.hold_end_s) + 1, s.time_s.size());
  if (last - first < std::max<std::size_t>(o.min_window_samples, 3)) return;
  const std::string why = p.note;
  fill_stats(s, first, last, p);
  p.max_temp_rate_c_per_min = std::abs(slope(s.time_s, s.freq_hz, first, last) / k_rough) * 60.0;
  p.used = true;
  p.note = fmt::format("used although not settled ({})", why);
}

}  // namespace

std::size_t PlateauDetection::used_count() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(holds.begin(), holds.end(), [](const Plateau& p) { return p.used; }));
}

PlateauDetection detect_plateaus(const ChamberSeries& s, const PlateauOptions& o) {
  PlateauDetection out;
  const std::size_t n = s.time_s.size();
  if (n < 2 || s.time_s.back() - s.time_s.front() < o.window_s) {
    out.status = PlateauStatus::too_few_samples;
    out.message = fmt::format("the log spans {:.0f} s; plateau detection needs more than one {:.0f} s window",
                              n < 2 ? 0.0 : s.time_s.back() - s.time_s.front(), o.window_s);
    return out;
  }
  // Four windows per sample at most (the stride is a quarter window): a
  // window far shorter than the sample interval holds no sample, and
  // --window-s 1e-320 made 10^324 of them (the run never ended).
  const double span_s = s.time_s.back() - s.time_s.front();
  if (!(span_s / (o.window_s / 4.0) <= 4.0 * static_cast<double>(n) + 16.0)) {
    out.status = PlateauStatus::too_few_samples;
    out.message = fmt::format("a {:g} s plateau window is far shorter than the sample interval ({:.3g} s on average)",
                              o.window_s, span_s / static_cast<double>(n - 1));
    return out;
  }
  const std::vector<Window> windows = make_windows(s, o);
  const std::vector<Hold> holds = find_holds(windows);
  for (const Hold& h : holds) {
    Plateau p;
    p.hold_start_s = windows[h.first_window].start_s;
    p.hold_end_s = std::min(windows[h.last_window].end_s, s.time_s.back());
    const std::size_t first = windows[h.first_window].first;
    const std::size_t last = windows[h.last_window].last;
    fill_stats(s, first, last, p);  // whole-hold means, replaced by the tail's if it settles
    out.holds.push_back(p);
  }
  std::vector<double> hold_temps;
  for (const auto& p : out.holds) hold_temps.push_back(p.chamber_temp_c);
  if (count_distinct(hold_temps, o.distinct_temp_c) < 2) {
    out.status = PlateauStatus::too_few_plateaus;
    out.message = hold_temps.empty()
                      ? std::string("need at least 2 temperature plateaus; the chamber never held a temperature")
                      : fmt::format(
                            "need at least 2 temperature plateaus; the chamber held only one temperature "
                            "({:.2f} °C)",
                            hold_temps.front());
    return out;
  }
  out.k_rough_hz_per_c = rough_k(out.holds);
  if (!(std::abs(out.k_rough_hz_per_c) > 0.0) || !std::isfinite(out.k_rough_hz_per_c)) {
    out.status = PlateauStatus::no_temperature_dependence;
    out.message = "the frequency does not change with the chamber temperature: no thermometer to calibrate";
    return out;
  }
  for (std::size_t i = 0; i < holds.size(); ++i)
    settle(s, windows, holds[i], out.k_rough_hz_per_c, o, out.holds[i]);
  auto distinct_used = [&] {
    std::vector<double> used_temps;
    for (const auto& p : out.holds)
      if (p.used) used_temps.push_back(p.chamber_temp_c);
    return count_distinct(used_temps, o.distinct_temp_c);
  };
  out.distinct_temperatures = distinct_used();
  if (out.distinct_temperatures < 2 && o.use_unsettled_holds) {
    const std::size_t settled = out.used_count();
    for (auto& p : out.holds)
      if (!p.used) use_unsettled(s, out.k_rough_hz_per_c, o, p);
    out.distinct_temperatures = distinct_used();
    out.warning = fmt::format(
        "only {} of {} chamber holds settled (|dT/dt| <= {:g} °C/min for {:g} s): all holds used, each averaged "
        "over its end; the lag may bias k and f0 (soak longer)",
        settled, out.holds.size(), o.max_temp_rate_c_per_min, o.min_settled_s);
  }
  if (out.distinct_temperatures < 2) {
    out.status = PlateauStatus::too_few_plateaus;
    out.message = fmt::format(
        "need at least 2 settled temperature plateaus; found {} of {} chamber holds settled "
        "(frequency settled = |dT/dt| <= {:g} °C/min for {:g} s; a longer soak is needed, or "
        "loosen --settle-rate)",
        out.distinct_temperatures, out.holds.size(), o.max_temp_rate_c_per_min, o.min_settled_s);
  }
  return out;
}

}  // namespace resotherm::calib
