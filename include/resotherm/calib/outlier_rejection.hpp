#pragma once
// Robust rejection of glitched samples in one column of a log: spikes (a bus
// error reading a full-scale word), short bursts (a PLL slip of a few
// samples), dropouts to 0 and stuck values (a reading repeated).
//
// Rule (Hampel's identifier with a gap test, applied once):
//   e_i = v_i − median(v over the centred window of `window` samples)
//   σ   = 1.4826 · MAD(v_{i+1} − 2v_i + v_{i−1}) / √6  (the noise; Gaussian-consistent)
//   flagged when |e_i| ≥ cut · σ, cut the first |e|/σ above `threshold` that
//   is at least gap_ratio × the next smaller |e|/σ (an empty octave below it).
// Why: a glitch (a full-scale word, a slip, a dropout to 0) is a population
// apart from the noise, far beyond its largest value; a real log's heavy
// tail (a board propped by hand, a knock: the BMI270 log reaches 51σ in a
// continuous tail) is data, and its least squares is what its author
// publishes. A centred median of 21 samples ignores a run of up to 10 bad
// samples (a slip of a few samples is well inside), follows ramps and a
// rate table's steps exactly (a median preserves monotone edges), and costs
// O(window) a sample. threshold 7: Gaussian noise exceeds 7σ once in 4·10¹¹
// samples and its largest of 10⁷ is about 5.7σ, so a clean log loses none
// and a glitch twice that is found.
// A flagged run is kept only when it enters or leaves by a jump of at least
// half its largest deviation: the median clips the peak of a smooth signal
// (a noiseless chamber profile turning from up to down, σ ≈ 1e-15) while its
// samples move by the signal's own step; a glitch jumps.
// Stuck values: a run of ≥ stuck_run equal values, in a column whose
// successive differences are zero in < 1 % of the log (a quantised sensor
// repeats by itself and is left alone); the run after its first value is
// flagged. σ = 0 (most of the log equals its median: quantised) falls back
// to the smallest non-zero |e|, one quantum.
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace resotherm::calib {

struct OutlierOptions {
  bool enabled = true;
  std::size_t window = 21;       // running median width, samples (odd)
  double threshold = 7.0;        // in units of the MAD's σ
  double gap_ratio = 2.0;        // the gap between the noise's tail and the glitches
  std::size_t stuck_run = 10;    // equal consecutive values that count as stuck
  double max_fraction = 0.02;    // a log with more rows flagged is refused
};

struct OutlierScan {
  std::vector<char> flagged;     // per sample
  std::size_t spikes = 0, stuck = 0;
  double sigma = 0;              // the MAD's σ of e
  double cut_sigma = HUGE_VAL;   // the cut found, in σ (HUGE_VAL: none)
  std::size_t count() const noexcept { return spikes + stuck; }
};

// The rows flagged, per column kind, and in any column.
struct OutlierCounts {
  std::size_t rate = 0, freq = 0, temperature = 0, rows = 0;
};

// Scans one column (NaN or ±inf values are flagged as spikes). With time_s,
// the median does not run across a pause (a step over 10× the median step):
// a log of sessions or bursts is scanned session by session.
OutlierScan scan_outliers(std::span<const double> values, const OutlierOptions& options = {},
                          std::span<const double> time_s = {});

// The running median of `values` over a centred window (shrunk symmetrically at the ends).
std::vector<double> running_median(std::span<const double> values, std::size_t window);

// Flagged samples replaced by linear interpolation between the nearest
// unflagged neighbours (the ends by the nearest one), in place.
void interpolate_flagged(std::span<double> values, std::span<const char> flagged);

}  // namespace resotherm::calib
