#include "binned_log.hpp"

#include <algorithm>
#include <cmath>

#include "resotherm/core/temperature_rate.hpp"

namespace resotherm::calib::detail {

BinnedLog::BinnedLog(const SeriesInput& in, const std::vector<double>& x, const std::vector<char>& use, bool table,
                     const SeriesOptions& o, double xmin, double xmax, double max_step_s, double noise_sd)
    : in_(in),
      x_(x),
      use_(use),
      o_(o),
      table_(table),
      n_(in.time_s.size()),
      stride_(std::max<std::size_t>(1, n_ / 1'000'000)),
      nb_(std::max<std::size_t>(o.bins, 2)),
      folds_(std::max<std::size_t>(o.cv_folds, 2)),
      t0_(in.time_s[0]),
      duration_s_(in.time_s[n_ - 1] - in.time_s[0]),
      xmin_(xmin),
      w_((xmax - xmin) / static_cast<double>(nb_)),
      max_step_s_(max_step_s),
      noise_sd_(noise_sd),
      direction_tau_s_(o.filter_tau_s > 0 ? o.filter_tau_s : 120.0),
      level_of_(n_, 0),
      r_(n_) {
  // A cell needs min_cell_s of data, or less on a log with little data (a
  // burst log: 20 s bursts, minutes apart): 1/(2·bins) of the data time.
  double data_s = 0;
  for (std::size_t i = 0; i < n_; ++i)
    if (use_[i]) data_s += step_s(i);
  min_cell_s_ = std::min(o.min_cell_s, data_s / (2.0 * static_cast<double>(nb_)));
}

std::string BinnedLog::find_levels() {
  if (!table_) return "";
  levels_.clear();
  for (std::size_t i = 0; i < n_; ++i)
    if (use_[i] && (levels_.empty() || in_.ref_rate[i] != levels_.back())) {
      if (std::find(levels_.begin(), levels_.end(), in_.ref_rate[i]) == levels_.end()) levels_.push_back(in_.ref_rate[i]);
      if (levels_.size() > 64)
        return "the reference rate takes more than 64 values: a rate table holds segments of constant rate";
    }
  if (levels_.size() < 2) return "the reference rate never changes: no scale factor";
  for (std::size_t i = 0; i < n_; ++i)
    level_of_[i] = static_cast<std::uint8_t>(std::find(levels_.begin(), levels_.end(), in_.ref_rate[i]) - levels_.begin());
  return "";
}

std::size_t BinnedLog::fold_of(double t) const {
  return std::min(folds_ - 1, static_cast<std::size_t>((t - t0_) / duration_s_ * static_cast<double>(folds_)));
}

std::size_t BinnedLog::bin_of(double xi) const {
  return std::min(nb_ - 1, static_cast<std::size_t>(std::max(0.0, (xi - xmin_) / w_)));
}

double BinnedLog::step_s(std::size_t i) const {
  const double dt = i + 1 < n_ ? in_.time_s[i + 1] - in_.time_s[i] : in_.time_s[i] - in_.time_s[i - 1];
  return std::min(dt, max_step_s_);
}

void BinnedLog::estimate_rate(double tau_s) {  // into r_, no new allocation
  core::TemperatureRateEstimator<double> est;
  for (std::size_t i = 0; i < n_; ++i) r_[i] = est.update(x_[i], i == 0 ? 0.0 : in_.time_s[i] - in_.time_s[i - 1], tau_s);
}

CellSet BinnedLog::build(double tau_s, double t_start) {
  estimate_rate(tau_s > 0 ? tau_s : direction_tau_s_);
  std::vector<double> absr;
  for (std::size_t i = 0; i < n_; i += stride_)
    if (use_[i] && in_.time_s[i] >= t_start) absr.push_back(std::abs(r_[i]));
  double r_thr = 0;
  if (!absr.empty()) {
    const auto k = static_cast<std::ptrdiff_t>(absr.size() * 95 / 100);
    std::nth_element(absr.begin(), absr.begin() + k, absr.end());
    r_thr = o_.direction_threshold * absr[static_cast<std::size_t>(k)];
  }
  const std::size_t nl = levels_.size();
  CellSet s;
  s.acc.assign(folds_ * nb_ * 3 * nl, CellSums{});
  s.bin_time.assign(nb_, 0.0);
  if (cell_base_.empty()) {  // (fold, bin) of each sample: the same for every τ
    cell_base_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i)
      cell_base_[i] = static_cast<std::uint32_t>((fold_of(in_.time_s[i]) * nb_ + bin_of(x_[i])) * 3);
  }
  const bool windowed = tau_s > 0 && !win_of_.empty();
  if (windowed) wsum_.assign(windows_.size(), 0.0);
  for (std::size_t i = 0; i < n_; ++i) {
    if (!use_[i] || in_.time_s[i] < t_start) continue;
    const std::size_t dir = r_[i] > r_thr ? 2 : (r_[i] < -r_thr ? 0 : 1);
    CellSums& c = s.acc[(cell_base_[i] + dir) * nl + level_of_[i]];
    const double dt = step_s(i);
    c.x += x_[i], c.y += in_.rate[i], c.r += tau_s > 0 ? r_[i] : 0.0, c.dur += dt, ++c.m;
    s.bin_time[(cell_base_[i] / 3) % nb_] += dt;
    if (windowed && win_of_[i] >= 0) wsum_[static_cast<std::size_t>(win_of_[i])] += r_[i];
  }
  return s;
}

std::vector<BinCell> BinnedLog::cells_of(const CellSet& s, std::size_t left_out) const {
  std::vector<BinCell> cells;
  const std::size_t nl = levels_.size();
  const std::size_t per_fold = nb_ * 3 * nl;
  for (std::size_t k = 0; k < per_fold; ++k) {
    CellSums c;
    for (std::size_t f = 0; f < folds_; ++f) {
      if (f == left_out) continue;
      const CellSums& q = s.acc[f * per_fold + k];
      c.x += q.x, c.y += q.y, c.r += q.r, c.dur += q.dur, c.m += q.m;
    }
    if (c.m == 0 || c.dur < min_cell_s_) continue;
    BinCell cell;
    cell.bin = k / (3 * nl);
    cell.direction = static_cast<int>((k / nl) % 3) - 1;
    const double cm = static_cast<double>(c.m);
    cell.x = c.x / cm, cell.rate = c.y / cm, cell.temp_rate = c.r / cm, cell.ref_rate = levels_[k % nl];
    cell.duration_s = c.dur, cell.samples = c.m;
    cell.std_error = noise_sd_ / std::sqrt(cm);
    cells.push_back(cell);
  }
  return cells;
}

int BinnedLog::bins_in(const std::vector<BinCell>& cells) const {
  std::vector<char> seen(nb_, 0);
  for (const auto& cl : cells) seen[cl.bin] = 1;
  return static_cast<int>(std::count(seen.begin(), seen.end(), 1));
}

void BinnedLog::make_windows(double t_score) {
  Window cur;
  bool open = false;
  double dur = 0;
  auto close = [&](std::size_t end) {
    if (open && dur >= 0.5 * o_.cv_window_s) {
      cur.end = end;
      const double m = static_cast<double>(cur.m);
      cur.x /= m, cur.y /= m;
      windows_.push_back(cur);
    }
    open = false;
  };
  for (std::size_t i = 0; i < n_; ++i) {
    // A left-out sample is skipped; a pause, a table step or a new block closes the window.
    if (!use_[i] || in_.time_s[i] < t_score) continue;
    if (open && (fold_of(in_.time_s[i]) != cur.fold || level_of_[i] != level_of_[cur.begin] ||
                 in_.time_s[i] - in_.time_s[i - 1] > max_step_s_ || dur >= o_.cv_window_s))
      close(i);
    if (!open) {
      cur = Window{i, i, fold_of(in_.time_s[i]), 0, 0, levels_[level_of_[i]], 0, 0};
      open = true, dur = 0;
    }
    cur.x += x_[i], cur.y += in_.rate[i], ++cur.m;
    dur += step_s(i);
  }
  close(n_);
  win_of_.assign(n_, -1);
  for (std::size_t k = 0; k < windows_.size(); ++k)
    for (std::size_t i = windows_[k].begin; i < windows_[k].end; ++i)
      if (use_[i]) win_of_[i] = static_cast<std::int32_t>(k);
}

std::vector<double> BinnedLog::window_rates() const {
  std::vector<double> wr(windows_.size(), 0.0);
  for (std::size_t k = 0; k < windows_.size() && k < wsum_.size(); ++k)
    wr[k] = wsum_[k] / static_cast<double>(windows_[k].m);
  return wr;
}

double BinnedLog::mean_rate(const Window& w) const {
  double rw = 0;
  for (std::size_t i = w.begin; i < w.end; ++i)
    if (use_[i]) rw += r_[i];
  return rw / static_cast<double>(w.m);
}

void BinnedLog::fold_ranges(std::vector<double>& lo, std::vector<double>& hi) const {
  lo.assign(folds_, HUGE_VAL), hi.assign(folds_, -HUGE_VAL);
  for (std::size_t i = 0; i < n_; i += stride_)
    if (use_[i]) {
      const std::size_t f = fold_of(in_.time_s[i]);
      lo[f] = std::min(lo[f], x_[i]), hi[f] = std::max(hi[f], x_[i]);
    }
}

}  // namespace resotherm::calib::detail
