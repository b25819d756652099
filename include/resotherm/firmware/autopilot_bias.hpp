#pragma once
// What PX4 and ArduPilot can hold of a model: a gyro bias polynomial of order
// ≤ 3 in the IMU's own temperature sensor (°C), in rad/s, with the
// temperature clamped to the calibrated range. Neither has a frequency
// thermometer, a scale factor against temperature or a dT/dt term.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/core/rate_unit.hpp"
#include "resotherm/firmware/export_model.hpp"

namespace resotherm::firmware {

// One gyro axis of an autopilot's calibration: the slot it fills (0 = x,
// 1 = y, 2 = z) and the model for it.
struct AutopilotAxis {
  int slot = 2;
  ExportModel model;
};

// The temperature range all the axes share (PX4's TC_G{n}_TMIN/TMAX and
// ArduPilot's INS_TCAL{n}_TMIN/TMAX are one per sensor): the intersection
// of the axes' calibrated ranges, so that no axis is used beyond its own.
struct SharedRange {
  double min_c = 0.0, max_c = 0.0;
};

// Throws ExportError for no axis, a slot outside 0..2 or given twice, an
// axis `stack` cannot represent (check_autopilot_representable), or ranges
// that do not overlap.
SharedRange check_autopilot_axes(const std::vector<AutopilotAxis>& axes, const char* stack);

// Throws ExportError saying why `stack` ("PX4", "ArduPilot") cannot represent
// the model: thermometer not a sensor in °C, order > 3, scale factor, rate term,
// unknown rate unit.
void check_autopilot_representable(const ExportModel& m, const char* stack);

// q(t_ref + t) = Σ bⱼ·tʲ, j = 0..3, in rad/s per °Cʲ (re-expanded in long double).
std::array<double, 4> bias_about_rad_s(const ExportModel& m, double t_ref_c);

// 0, 1, 2 for "x", "y", "z" (also "0", "1", "2"); nullopt otherwise.
std::optional<int> parse_axis(const std::string& axis);

}  // namespace resotherm::firmware
