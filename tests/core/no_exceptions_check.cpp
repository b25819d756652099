// Compiled with -fno-exceptions -fno-rtti -Werror: the embeddable core must
// build as firmware builds it, for float and double.
#include "resotherm/core/binomial.hpp"
#include "resotherm/core/compensator.hpp"

template <typename Scalar>
static int check() {
  resotherm::core::CompensationModel<Scalar, 4> model;
  model.thermometer = {Scalar(0.0536), Scalar(3837.47)};
  model.bias.count = 3;
  model.bias.coefficients[0] = Scalar(1469.5);
  model.bias.coefficients[1] = Scalar(-36.92);
  model.bias.coefficients[2] = Scalar(-0.25);
  model.freq_min_hz = Scalar(3836.9);
  model.freq_max_hz = Scalar(3840.2);
  resotherm::core::Compensator<Scalar, 4> comp(model);
  auto s = comp(Scalar(3837.47), Scalar(1469.5));  // T̂ = 0: the bias is c0
  static_assert(resotherm::core::binomial<Scalar>(4, 2) == Scalar(6));
  static_assert(resotherm::core::parse_thermometer_kind("none") == resotherm::core::ThermometerKind::none);
  return (s.rate == Scalar(0) && s.in_range) ? 0 : 1;
}

int main() { return check<float>() + check<double>(); }
