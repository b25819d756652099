#include "resotherm/calib/outlier_rejection.hpp"

#include <algorithm>
#include <cmath>

namespace resotherm::calib {

std::vector<double> running_median(std::span<const double> v, std::size_t window) {
  const std::size_t n = v.size(), half = std::max<std::size_t>(window, 1) / 2;
  std::vector<double> out(n);
  // A sorted copy of the window [lo, hi): insert the samples entering, erase
  // those leaving. Near the ends the window shrinks symmetrically (always an
  // odd count, centred: a step near an end is not averaged into a glitch).
  std::vector<double> w;
  w.reserve(2 * half + 2);
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = std::min({half, i, n - 1 - i});
    const std::size_t want_lo = i - k, want_hi = i + k + 1;
    while (hi < want_hi) w.insert(std::upper_bound(w.begin(), w.end(), v[hi]), v[hi]), ++hi;
    while (lo < want_lo) w.erase(std::lower_bound(w.begin(), w.end(), v[lo])), ++lo;
    out[i] = w[w.size() / 2];
  }
  return out;
}

namespace {

// Pauses: indices i where the step t[i] − t[i−1] exceeds 10× the median step.
std::vector<std::size_t> segment_starts(std::span<const double> t) {
  std::vector<std::size_t> starts{0};
  if (t.size() < 3) return starts;
  const std::size_t stride = std::max<std::size_t>(1, t.size() / 100'000);
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); i += stride) d.push_back(t[i] - t[i - 1]);
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  const double limit = 10.0 * *mid;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] - t[i - 1] > limit) starts.push_back(i);
  return starts;
}

}  // namespace

OutlierScan scan_outliers(std::span<const double> v, const OutlierOptions& o, std::span<const double> time_s) {
  OutlierScan s;
  const std::size_t n = v.size();
  s.flagged.assign(n, 0);
  if (!o.enabled || n < 3) return s;
  // Non-finite values are glitches; the median runs over stand-ins for them.
  std::vector<char> non_finite(n, 0);
  std::vector<double> finite(v.begin(), v.end());
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(finite[i])) finite[i] = i > 0 ? finite[i - 1] : 0.0, non_finite[i] = 1;
  std::vector<std::size_t> starts = time_s.size() == n ? segment_starts(time_s) : std::vector<std::size_t>{0};
  starts.push_back(n);
  auto medians = [&](const std::vector<double>& x) {
    std::vector<double> med;
    med.reserve(n);
    for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
      const auto part = running_median(std::span<const double>(x).subspan(starts[k], starts[k + 1] - starts[k]), o.window);
      med.insert(med.end(), part.begin(), part.end());
    }
    return med;
  };
  // σ of the noise from second differences, v_{i+1} − 2v_i + v_{i−1} (MAD /
  // √6): they cancel a ramp's slope, which first differences keep (up and
  // down ramps make them bimodal), and on a ramp whose steps exceed the
  // noise the running median equals the sample, so v − median would say
  // σ ≈ 0.
  const std::size_t stride = std::max<std::size_t>(1, n / 1'000'000);
  std::vector<double> d;
  std::size_t zero_steps = 0, steps = 0;
  for (std::size_t i = 1; i + 1 < n; i += stride)
    if (!non_finite[i - 1] && !non_finite[i] && !non_finite[i + 1]) {
      d.push_back(finite[i + 1] - 2 * finite[i] + finite[i - 1]);
      ++steps, zero_steps += finite[i] == finite[i - 1];
    }
  if (!d.empty()) {
    auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    const double centre = *mid;
    for (double& x : d) x = std::abs(x - centre);
    std::nth_element(d.begin(), mid, d.end());
    s.sigma = 1.4826 * *mid / std::sqrt(6.0);
    if (!(s.sigma > 0)) {  // quantised: one quantum
      double q = HUGE_VAL;
      for (double x : d)
        if (x > 0) q = std::min(q, x);
      s.sigma = std::isfinite(q) ? q : 0.0;
    }
  }
  std::vector<char> flagged = non_finite;
  if (s.sigma > 0) {
    const std::vector<double> med = medians(finite);
    // The tail beyond half the threshold, in σ, ascending; the cut is the
    // first value above the threshold at least gap_ratio× the one below it.
    std::vector<double> tail;
    for (std::size_t i = 0; i < n; ++i) {
      const double z = std::abs(finite[i] - med[i]) / s.sigma;
      if (!non_finite[i] && z > 0.5 * o.threshold) tail.push_back(z);
    }
    std::sort(tail.begin(), tail.end());
    for (std::size_t j = 0; j < tail.size(); ++j)
      if (tail[j] > o.threshold && (j == 0 || tail[j] >= o.gap_ratio * tail[j - 1])) {
        s.cut_sigma = tail[j];
        break;
      }
    if (std::isfinite(s.cut_sigma)) {
      for (std::size_t i = 0; i < n; ++i)
        if (std::abs(finite[i] - med[i]) >= s.cut_sigma * s.sigma) flagged[i] = 1;
      // Once more against the median of the series with the glitches
      // interpolated: a slip of a few samples shifts the median of its
      // neighbours on a ramp by a few steps, which is not theirs to pay.
      std::vector<double> repaired = finite;
      interpolate_flagged(repaired, flagged);
      const std::vector<double> med2 = medians(repaired);
      for (std::size_t i = 0; i < n; ++i)
        flagged[i] = non_finite[i] || std::abs(finite[i] - med2[i]) >= s.cut_sigma * s.sigma;
      // A glitch enters and leaves by a jump; a median clipping the peak of
      // a smooth signal (a noiseless chamber profile turning from up to down)
      // deviates while its samples move by the signal's own step. A run is
      // kept when a jump at one of its ends is at least half its largest
      // deviation.
      for (std::size_t a = 0; a < n;) {
        if (!flagged[a] || non_finite[a]) {
          ++a;
          continue;
        }
        std::size_t b = a;
        double dev = 0;
        while (b < n && flagged[b] && !non_finite[b]) dev = std::max(dev, std::abs(finite[b] - med2[b])), ++b;
        double jump = 0;
        if (a > 0) jump = std::abs(finite[a] - finite[a - 1]);
        if (b < n) jump = std::max(jump, std::abs(finite[b - 1] - finite[b]));
        if (jump < 0.5 * dev)
          for (std::size_t i = a; i < b; ++i) flagged[i] = 0;
        a = b;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (flagged[i]) s.flagged[i] = 1, ++s.spikes;
  if (o.stuck_run >= 2 && steps > 0 && static_cast<double>(zero_steps) < 0.01 * static_cast<double>(steps)) {
    std::size_t start = 0;
    for (std::size_t i = 1; i <= n; ++i) {
      if (i < n && v[i] == v[start]) continue;
      if (i - start >= o.stuck_run)
        for (std::size_t j = start + 1; j < i; ++j)
          if (!s.flagged[j]) s.flagged[j] = 1, ++s.stuck;
      start = i;
    }
  }
  return s;
}

void interpolate_flagged(std::span<double> v, std::span<const char> flagged) {
  const std::size_t n = v.size();
  std::size_t last_good = n;  // none yet
  for (std::size_t i = 0; i < n; ++i) {
    if (flagged[i]) continue;
    if (i > 0 && flagged[i - 1]) {
      for (std::size_t j = (last_good == n ? 0 : last_good + 1); j < i; ++j)
        v[j] = last_good == n ? v[i]
                              : v[last_good] + (v[i] - v[last_good]) * static_cast<double>(j - last_good) /
                                                   static_cast<double>(i - last_good);
    }
    last_good = i;
  }
  if (last_good != n)
    for (std::size_t j = last_good + 1; j < n; ++j) v[j] = v[last_good];
}

}  // namespace resotherm::calib
