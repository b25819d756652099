#include "resotherm/sim/chamber_profile.hpp"

#include <cmath>

namespace resotherm::sim {

double ChamberProfile::temperature_c(double time_s) const noexcept {
  if (points_.empty()) return 0.0;
  if (time_s <= points_.front().time_s) return points_.front().temp_c;
  if (time_s >= points_.back().time_s) return points_.back().temp_c;
  // Binary search for the segment [i−1, i] holding time_s.
  std::size_t lo = 0, hi = points_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (points_[mid].time_s <= time_s ? lo : hi) = mid;
  }
  const ProfilePoint& a = points_[lo];
  const ProfilePoint& b = points_[hi];
  const double f = (time_s - a.time_s) / (b.time_s - a.time_s);
  return a.temp_c + f * (b.temp_c - a.temp_c);
}

const char* ChamberProfile::problem() const noexcept {
  if (points_.size() < 2) return "a chamber profile needs at least two points";
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!std::isfinite(points_[i].time_s) || !std::isfinite(points_[i].temp_c)) return "a profile value is not finite";
    if (i > 0 && !(points_[i].time_s > points_[i - 1].time_s)) return "profile times must increase strictly";
  }
  if (points_.front().time_s != 0.0) return "a chamber profile must start at time 0";
  return nullptr;
}

ChamberProfile stepped_profile(double start_c, const std::vector<double>& setpoints_c, double ramp_c_per_min,
                               double soak_s, std::vector<Soak>* plateaus) {
  std::vector<ProfilePoint> points{{0.0, start_c}};
  double t = 0.0, temp = start_c;
  for (double sp : setpoints_c) {
    const double ramp_s = std::abs(sp - temp) / ramp_c_per_min * 60.0;
    if (ramp_s > 0.0) {
      t += ramp_s;
      points.push_back({t, sp});
    }
    if (plateaus) plateaus->push_back({sp, t, t + soak_s});
    t += soak_s;
    points.push_back({t, sp});
    temp = sp;
  }
  return ChamberProfile(std::move(points));
}

}  // namespace resotherm::sim
