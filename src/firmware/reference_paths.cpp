#include "resotherm/firmware/reference_paths.hpp"

#include <cmath>

namespace resotherm::firmware {

namespace {

template <typename T>
T horner_from_zero(const std::vector<double>& c, T x) noexcept {
  T q = 0;  // as core::BiasPolynomial: from 0, top coefficient first
  for (std::size_t i = c.size(); i-- > 0;) q = q * x + static_cast<T>(c[i]);
  return q;
}

}  // namespace

double thermometer_x_f64(const ExportModel& m, double input) noexcept {
  switch (m.kind) {
    case ThermometerKind::frequency: return (input - m.f0_hz) / m.k_hz_per_c;  // eq. (16)
    case ThermometerKind::none: return input - m.freq_ref_hz;
    case ThermometerKind::sensor: break;
  }
  return input;
}

double compensate_f64(const ExportModel& m, double input, double rate) noexcept {
  const double x = thermometer_x_f64(m, input);
  const double q = horner_from_zero(m.bias_coefficients, x);
  if (m.scale_factor_ppm.empty()) return rate - q;
  const double s = horner_from_zero(m.scale_factor_ppm, x);
  return (rate - q) / (1.0 + 1e-6 * s);
}

bool in_range_f64(const ExportModel& m, double input) noexcept {
  return input >= m.range_min && input <= m.range_max;
}

void init_rate_state_f64(const ExportModel& m, DoubleRateState& s, double dt_s) noexcept {
  s = DoubleRateState{};
  const double tau = m.rate_term ? m.rate_term->filter_tau_s : 0.0;
  s.alpha = dt_s / (tau + dt_s);
}

double compensate_step_f64(const ExportModel& m, DoubleRateState& s, double input, double rate) noexcept {
  const double x = thermometer_x_f64(m, input);
  const double tau = m.rate_term ? m.rate_term->filter_tau_s : 1.0;
  const double d = m.rate_term ? m.rate_term->coefficient : 0.0;
  double r = 0.0;
  if (!s.started) {
    s.started = 1;
    s.xf = x;
  } else {
    s.xf += s.alpha * (x - s.xf);
    r = 60.0 * (x - s.xf) / tau;
  }
  const double q = horner_from_zero(m.bias_coefficients, x);
  if (m.scale_factor_ppm.empty()) return rate - q - d * r;
  const double sf = horner_from_zero(m.scale_factor_ppm, x);
  return (rate - q - d * r) / (1.0 + 1e-6 * sf);
}

long double compensate_exact(const ExportModel& m, long double input, long double rate) noexcept {
  long double x = input;
  if (m.kind == ThermometerKind::frequency)
    x = (input - m.f0_hz) / static_cast<long double>(m.k_hz_per_c);
  else if (m.kind == ThermometerKind::none)
    x = input - m.freq_ref_hz;
  const long double q = horner_from_zero<long double>(m.bias_coefficients, x);
  if (m.scale_factor_ppm.empty()) return rate - q;
  return (rate - q) / (1.0L + 1e-6L * horner_from_zero<long double>(m.scale_factor_ppm, x));
}

FloatErrorReport float_error_sweep(const ExportModel& m, const FloatProgram& p, std::size_t points) {
  FloatErrorReport out;
  out.points = points < 2 ? 2 : points;
  const double span = m.range_max - m.range_min;
  for (std::size_t i = 0; i < out.points; ++i) {
    const double in = i + 1 == out.points ? m.range_max
                                          : m.range_min + span * (static_cast<double>(i) / static_cast<double>(out.points - 1));
    const float fin = p.kind == ThermometerKind::sensor ? static_cast<float>(in) : static_cast<float>(in - p.input_ref);
    const long double err =
        std::fabs(static_cast<long double>(compensate_f32(p, fin, 0.0f)) - compensate_exact(m, in, 0.0L));
    if (static_cast<double>(err) > out.max_abs_error) {
      out.max_abs_error = static_cast<double>(err);
      out.at_input = in;
    }
  }
  return out;
}

}  // namespace resotherm::firmware
