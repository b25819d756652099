#pragma once
// `resotherm export --format ardupilot-params`: NAME,VALUE lines for ArduPilot's
// IMU temperature calibration (libraries/AP_InertialSensor/AP_InertialSensor_tempcal.cpp):
//   correction = −P(clamp(T) − 35) + P(clamp(T_cal) − 35),
//   P(t) = (GYR1 + (GYR2 + GYR3·t)·t)·t · 1e-6   (TEMP_REFERENCE 35 °C, SCALE_FACTOR 1e6),
// rad/s, T clamped to [TMIN, TMAX]; T_cal = INS_GYR{n}_CALTEMP, the temperature
// of the boot-time gyro offsets (INS_GYROFFS_*), which hold the constant term:
// with offsets q(T_cal) the two together remove q(T).
// Every axis given is written in its slot (GYR{k}_X/Y/Z); TMIN and TMAX are
// one per IMU: the axes' shared range.
#include <string>
#include <vector>

#include "resotherm/firmware/autopilot_bias.hpp"

namespace resotherm::firmware {

inline constexpr double ardupilot_temp_reference_c = 35.0;  // TEMP_REFERENCE
inline constexpr double ardupilot_scale_factor = 1e6;       // SCALE_FACTOR

struct ArduPilotParamsOptions {
  int instance = 1;  // n of INS_TCAL{n}_*: 1..3
  std::string generator = "resotherm";
};

// Throws ExportError (with the reason) for an axis ArduPilot cannot represent.
std::string export_ardupilot_params(const std::vector<AutopilotAxis>& axes, const ArduPilotParamsOptions& options = {});

}  // namespace resotherm::firmware
