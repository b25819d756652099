// Calibrates three points and compensates one sample through resotherm's
// calib, io and core modules: exit 0 when the numbers are right.
#include <cmath>
#include <cstdio>

#include "resotherm/calib/calibration.hpp"
#include "resotherm/core/compensator.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/version.hpp"

int main() {
  using namespace resotherm;
  // f = 0.05·T + 3800 Hz, bias 100 + 2·T °/h.
  const calib::CalibrationPoint points[] = {{-10, 3799.5, 80, 0}, {20, 3801.0, 140, 0}, {50, 3802.5, 200, 0}};
  const calib::Calibration c = calib::calibrate(points, {.bias_order = 1});
  if (!c.ok()) return std::puts(c.message.c_str()), 1;
  model::AxisModel axis;
  axis.thermometer.k_hz_per_c = c.thermometer.k_hz_per_c;
  axis.thermometer.f0_hz = c.thermometer.f0_hz;
  axis.bias.coefficients = c.bias.coefficients;
  core::Compensator<double> comp(io::to_core<double>(axis));
  const double out = comp(3801.0, 150.0).rate;  // T̂ = 20 °C, q = 140 °/h
  std::printf("resotherm %s: compensated %.9g dph (expected 10)\n", resotherm::version, out);
  return std::abs(out - 10.0) < 1e-9 ? 0 : 1;
}
