#pragma once
// Filling an AxisCalibration (internal to calib): a failure with its status
// and reason, or the result of a plateau calibration.
#include <string>
#include <utility>
#include <vector>

#include "resotherm/calib/series_calibration.hpp"

namespace resotherm::calib::detail {

struct Failure {
  SeriesStatus status;
  std::string why;
};

inline AxisCalibration failed(AxisCalibration c, SeriesStatus s, std::string why) {
  c.status = s;
  c.message = std::move(why);
  return c;
}

inline AxisCalibration failed(AxisCalibration c, const Failure& f) { return failed(std::move(c), f.status, f.why); }

// The plateau calibration into an AxisCalibration.
inline void from_plateaus(const Calibration& cal, AxisCalibration& a) {
  a.thermometer = cal.thermometer;
  a.bias = cal.bias;
  const std::size_t p = cal.bias.std_errors.size();
  std::vector<std::vector<double>> cov(p, std::vector<double>(p, 0.0));
  for (std::size_t i = 0; i < p; ++i) cov[i][i] = cal.bias.std_errors[i] * cal.bias.std_errors[i];
  a.bias_covariance = std::move(cov);
  a.freq_min_hz = cal.freq_min_hz, a.freq_max_hz = cal.freq_max_hz;
  a.temp_hat_min_c = a.x_min = cal.temp_hat_min_c;
  a.temp_hat_max_c = a.x_max = cal.temp_hat_max_c;
}

}  // namespace resotherm::calib::detail
