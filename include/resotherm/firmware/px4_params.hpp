#pragma once
// `resotherm export --format px4-params`: a QGroundControl/PX4 .params file
// (tab separated: vehicle id, component id, name, value, MAV_PARAM_TYPE) for
// PX4's temperature compensation (src/modules/temperature_compensation,
// TemperatureCompensation::calc_thermal_offsets_3D):
//   offset = X0 + X1·dT + X2·dT² + X3·dT³,  dT = clamp(T, TMIN, TMAX) − TREF,
//   corrected = raw − offset, rad/s; TC_G_ENABLE = 1 switches it on.
// Only the chosen axis' coefficients are written, so importing the file
// leaves the other axes' as they were.
#include <cstdint>
#include <string>

#include "resotherm/firmware/export_model.hpp"

namespace resotherm::firmware {

struct Px4ParamsOptions {
  int instance = 0;            // n of TC_G{n}_*: 0..3
  int axis = 2;                // 0 = x, 1 = y, 2 = z
  std::int64_t device_id = 0;  // TC_G{n}_ID: the gyro's device id (PX4 applies nothing unless it matches)
  std::string generator = "resotherm";
};

// TREF is the centre of the calibrated range. Throws ExportError (with the
// reason) for a model PX4 cannot represent or options out of range.
std::string export_px4_params(const ExportModel& model, const Px4ParamsOptions& options = {});

}  // namespace resotherm::firmware
