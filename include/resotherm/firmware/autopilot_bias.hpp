#pragma once
// What PX4 and ArduPilot can hold of a model: a gyro bias polynomial of order
// ≤ 3 in the IMU's own temperature sensor (°C), in rad/s, with the
// temperature clamped to the calibrated range. Neither has a frequency
// thermometer, a scale factor against temperature or a dT/dt term.
#include <array>
#include <optional>
#include <string>

#include "resotherm/firmware/export_model.hpp"

namespace resotherm::firmware {

// rad/s per one rate unit: °/h, °/s, rad/s (and the spellings deg/h, dph,
// deg/s, dps, rad/s); nullopt for anything else.
std::optional<double> rad_per_s_per_unit(const std::string& rate_unit);

// Throws ExportError saying why `stack` ("PX4", "ArduPilot") cannot represent
// the model: thermometer not a sensor in °C, order > 3, scale factor, rate term,
// unknown rate unit.
void check_autopilot_representable(const ExportModel& m, const char* stack);

// q(t_ref + t) = Σ bⱼ·tʲ, j = 0..3, in rad/s per °Cʲ (re-expanded in long double).
std::array<double, 4> bias_about_rad_s(const ExportModel& m, double t_ref_c);

// 0, 1, 2 for "x", "y", "z" (also "0", "1", "2"); nullopt otherwise.
std::optional<int> parse_axis(const std::string& axis);

}  // namespace resotherm::firmware
