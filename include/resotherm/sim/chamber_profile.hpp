#pragma once
// The chamber's (or the room's) air temperature over time: breakpoints joined
// by straight lines, held constant before the first and after the last.
#include <vector>

namespace resotherm::sim {

struct ProfilePoint {
  double time_s = 0.0;
  double temp_c = 0.0;
};

// A soak plateau of a stepped profile: the setpoint and the time it is held.
struct Soak {
  double setpoint_c = 0.0;
  double start_s = 0.0;  // the chamber reaches the setpoint
  double end_s = 0.0;    // the chamber leaves it
};

class ChamberProfile {
 public:
  ChamberProfile() = default;
  // Breakpoints with strictly increasing times (checked by the caller: see
  // validate()).
  explicit ChamberProfile(std::vector<ProfilePoint> points) : points_(std::move(points)) {}

  double temperature_c(double time_s) const noexcept;
  const std::vector<ProfilePoint>& points() const noexcept { return points_; }
  double end_time_s() const noexcept { return points_.empty() ? 0.0 : points_.back().time_s; }
  // Empty if usable, else why not (no points, times not increasing, ...).
  const char* problem() const noexcept;

 private:
  std::vector<ProfilePoint> points_;
};

// A stepped chamber test: from start_c, ramp at ramp_c_per_min to each
// setpoint in turn and hold it for soak_s (the seed paper §3.1: −10…50 °C
// every 10 °C, 1.5 h each). The plateaus are returned through `plateaus`.
ChamberProfile stepped_profile(double start_c, const std::vector<double>& setpoints_c,
                               double ramp_c_per_min, double soak_s, std::vector<Soak>* plateaus = nullptr);

}  // namespace resotherm::sim
