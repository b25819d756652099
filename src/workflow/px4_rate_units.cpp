#include "resotherm/workflow/px4_rate_units.hpp"

#include <utility>

#include "resotherm/io/ulog_reader.hpp"
#include "resotherm/workflow/column_names.hpp"

namespace resotherm::workflow {

core::RateUnit px4_rate_unit(std::string_view topic, std::string_view field) {
  static const std::pair<std::string_view, std::string_view> rates[] = {
      {"sensor_gyro", "x"},
      {"sensor_gyro", "y"},
      {"sensor_gyro", "z"},
      {"sensor_combined", "gyro_rad[0]"},
      {"sensor_combined", "gyro_rad[1]"},
      {"sensor_combined", "gyro_rad[2]"},
      {"vehicle_angular_velocity", "xyz[0]"},
      {"vehicle_angular_velocity", "xyz[1]"},
      {"vehicle_angular_velocity", "xyz[2]"}};
  for (const auto& [t, f] : rates)
    if (t == topic && f == field) return core::RateUnit::rad_per_s;
  return core::RateUnit::unknown;
}

core::RateUnit px4_rate_unit_of(const std::string& topic_spec, const std::string& rate_cols, const char* option) {
  return px4_rate_unit_of(topic_spec, column_names(rate_cols, option));
}

core::RateUnit px4_rate_unit_of(const std::string& topic_spec, const std::vector<std::string>& columns) {
  std::string name;
  unsigned instance = 0;
  if (!io::parse_topic_spec(topic_spec, name, instance)) return core::RateUnit::unknown;
  core::RateUnit unit = core::RateUnit::unknown;
  for (const std::string& c : columns) {
    const core::RateUnit u = px4_rate_unit(name, c);
    if (u == core::RateUnit::unknown || (unit != core::RateUnit::unknown && u != unit)) return core::RateUnit::unknown;
    unit = u;
  }
  return unit;
}

}  // namespace resotherm::workflow
