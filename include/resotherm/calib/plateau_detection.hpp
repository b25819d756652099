#pragma once
// Temperature plateaus of a chamber log (docs/physics.md): where the chamber holds
// a setpoint AND the resonance frequency has settled, not where the setpoint
// holds alone. The resonator sits in vacuum and lags the chamber by minutes
// to tens of minutes, so the first part of every hold is still a transient.
//
// Method. The log is cut into windows of `window_s` seconds (stride a quarter
// of that). In each window a least-squares line is fitted to the chamber
// temperature and to the frequency.
//   held    : |chamber slope| ≤ max_chamber_rate_c_per_min.
//   settled : held and |frequency slope| / |k_rough| ≤ max_temp_rate_c_per_min,
//             i.e. the temperature the resonator reports changes by less than
//             that. k_rough is the slope of hold-mean frequency against
//             hold-mean chamber temperature (only used to scale the test).
// A hold is a run of consecutive held windows. Its settled stretch is the last
// run of settled windows in it; the plateau's tail is the last
// `tail_fraction` of that stretch, and the means and SDs are over the tail.
// Holds that never settle are left out, unless fewer than 2 temperatures
// settle at all: then all holds are used, with a warning (see
// use_unsettled_holds). The bias model hardly suffers from that (f and rate
// are read together at the resonator's temperature); k and f0 do.
// For a first-order lag of time constant τ the temperature error where the
// stretch starts is at most max_temp_rate·τ and decays from there.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace resotherm::calib {

struct PlateauOptions {
  // Length of the window in which slopes are judged, s. Long enough to
  // average the frequency noise, short against a soak (the paper soaks 1.5 h).
  double window_s = 600.0;
  // The chamber holds when its fitted slope within a window is at most this,
  // °C/min. Ramps between setpoints run at about 0.5–2 °C/min.
  double max_chamber_rate_c_per_min = 0.05;
  // The frequency has settled when the temperature it implies changes by at
  // most this in a window, °C/min.
  double max_temp_rate_c_per_min = 0.02;
  // A settled stretch shorter than this is not a plateau, s.
  double min_settled_s = 900.0;
  // Share of the settled stretch, at its end, that the plateau averages.
  double tail_fraction = 0.5;
  // A window with fewer samples than this (a gap in the log) breaks a hold.
  std::size_t min_window_samples = 8;
  // When fewer than 2 temperatures settle (soaks too short for the lag), use
  // every hold anyway, averaged over its last max(min_settled_s, a quarter of
  // the hold), and say so (PlateauDetection::warning). false: fail instead.
  bool use_unsettled_holds = true;
  // Plateaus whose chamber means differ by less than this count as one
  // temperature when counting distinct temperatures, °C.
  double distinct_temp_c = 1.0;
};

// One chamber log as plain columns of equal length; time strictly increasing.
struct ChamberSeries {
  std::span<const double> time_s;
  std::span<const double> chamber_temp_c;
  std::span<const double> freq_hz;
  std::span<const double> rate;  // gyro output, the rate column's unit
};

struct Plateau {
  double hold_start_s = 0.0;  // the chamber hold this plateau lies in
  double hold_end_s = 0.0;
  double start_s = 0.0;       // the averaged tail
  double end_s = 0.0;
  std::size_t first = 0;      // tail samples are [first, first + samples)
  std::size_t samples = 0;
  double chamber_temp_c = 0.0, chamber_temp_sd_c = 0.0;
  double freq_hz = 0.0, freq_sd_hz = 0.0;
  double rate = 0.0, rate_sd = 0.0;
  // Largest |dT̂/dt| of the windows in the tail, °C/min (the settledness).
  double max_temp_rate_c_per_min = 0.0;
  bool used = false;     // averaged into a calibration point
  bool settled = false;  // the frequency met the settled criterion (else a fallback)
  std::string note;      // why not used, or why used although not settled
};

enum class PlateauStatus { ok, too_few_samples, no_temperature_dependence, too_few_plateaus };

struct PlateauDetection {
  PlateauStatus status = PlateauStatus::ok;
  std::string message;          // why, when status != ok
  std::vector<Plateau> holds;   // every chamber hold, in time order; `used` marks the plateaus
  double k_rough_hz_per_c = 0.0;
  std::size_t distinct_temperatures = 0;  // among the used plateaus
  std::string warning;  // non-empty when unsettled holds were used
  std::size_t used_count() const noexcept;
  bool ok() const noexcept { return status == PlateauStatus::ok; }
};

// Finds the plateaus. Needs at least 2 used plateaus at distinct temperatures
// for status ok.
PlateauDetection detect_plateaus(const ChamberSeries& series, const PlateauOptions& options = {});

}  // namespace resotherm::calib
