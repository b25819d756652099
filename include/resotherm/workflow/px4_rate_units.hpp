#pragma once
// The unit of PX4's angular-rate fields (rad/s): what a ULog input's rate
// column has unless the user says otherwise.
#include <string>
#include <string_view>
#include <vector>

#include "resotherm/core/rate_unit.hpp"

namespace resotherm::workflow {

// rad_per_s when `field` of the PX4 topic `topic` is an angular rate PX4
// logs in rad/s (sensor_gyro x, y, z; sensor_combined gyro_rad[i];
// vehicle_angular_velocity xyz[i]), else unknown.
core::RateUnit px4_rate_unit(std::string_view topic, std::string_view field);

// rad_per_s when every column of `rate_cols` (comma-separated; `option`
// names the list in messages) is a PX4 gyro field of the topic of
// `topic_spec` (px4_rate_unit), else unknown (also for a spec that is no topic).
core::RateUnit px4_rate_unit_of(const std::string& topic_spec, const std::string& rate_cols, const char* option);
// The same of columns already listed (adev --col x,y,z, hat's three).
core::RateUnit px4_rate_unit_of(const std::string& topic_spec, const std::vector<std::string>& columns);

}  // namespace resotherm::workflow
