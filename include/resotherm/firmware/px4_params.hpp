#pragma once
// `resotherm export --format px4-params`: a QGroundControl/PX4 .params file
// (tab separated: vehicle id, component id, name, value, MAV_PARAM_TYPE) for
// PX4's temperature compensation (src/modules/temperature_compensation,
// TemperatureCompensation::calc_thermal_offsets_3D):
//   offset = X0 + X1·dT + X2·dT² + X3·dT³,  dT = clamp(T, TMIN, TMAX) − TREF,
//   corrected = raw − offset, rad/s; TC_G_ENABLE = 1 switches it on.
// The axes given are written, each in its own slot (TC_G{n}_X{k}_{slot});
// a slot not given is left out, so importing the file leaves it as it was.
// TREF, TMIN and TMAX are one per sensor: the axes' shared range.
#include <cstdint>
#include <string>
#include <vector>

#include "resotherm/firmware/autopilot_bias.hpp"

namespace resotherm::firmware {

struct Px4ParamsOptions {
  int instance = 0;            // n of TC_G{n}_*: 0..3
  std::int64_t device_id = 0;  // TC_G{n}_ID: the gyro's device id (PX4 applies nothing unless it matches)
  std::string generator = "resotherm";
};

// TREF is the centre of the shared range. Throws ExportError (with the
// reason) for an axis PX4 cannot represent or options out of range.
std::string export_px4_params(const std::vector<AutopilotAxis>& axes, const Px4ParamsOptions& options = {});

}  // namespace resotherm::firmware
