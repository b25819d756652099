#pragma once
// `resotherm export --format ardupilot-params`: NAME,VALUE lines for ArduPilot's
// IMU temperature calibration (libraries/AP_InertialSensor/AP_InertialSensor_tempcal.cpp):
//   correction = −P(clamp(T) − 35) + P(clamp(T_cal) − 35),
//   P(t) = (GYR1 + (GYR2 + GYR3·t)·t)·t · 1e-6   (TEMP_REFERENCE 35 °C, SCALE_FACTOR 1e6),
// rad/s, T clamped to [TMIN, TMAX]; T_cal = INS_GYR{n}_CALTEMP, the temperature
// of the boot-time gyro offsets (INS_GYROFFS_*), which hold the constant term:
// with offsets q(T_cal) the two together remove q(T).
#include <string>

#include "resotherm/firmware/export_model.hpp"

namespace resotherm::firmware {

inline constexpr double ardupilot_temp_reference_c = 35.0;  // TEMP_REFERENCE
inline constexpr double ardupilot_scale_factor = 1e6;       // SCALE_FACTOR

struct ArduPilotParamsOptions {
  int instance = 1;  // n of INS_TCAL{n}_*: 1..3
  int axis = 2;      // 0 = X, 1 = Y, 2 = Z
  std::string generator = "resotherm";
};

// Throws ExportError (with the reason) for a model ArduPilot cannot represent.
std::string export_ardupilot_params(const ExportModel& model, const ArduPilotParamsOptions& options = {});

}  // namespace resotherm::firmware
