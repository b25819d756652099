#include "resotherm/firmware/float_reexpansion.hpp"

#include <fmt/core.h>

#include <cmath>
#include <limits>

namespace resotherm::firmware {

std::vector<long double> reexpand(const std::vector<long double>& c, long double x_ref, long double g) {
  // Taylor shift by synthetic division: after pass i, b[i] = p⁽ⁱ⁾(x_ref)/i!.
  std::vector<long double> b = c;
  const std::size_t n = b.size();
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (std::size_t j = n - 1; j-- > i;) b[j] += x_ref * b[j + 1];
  long double gj = 1.0L;
  for (std::size_t j = 0; j < n; ++j, gj *= g) b[j] *= gj;
  return b;
}

namespace {

std::vector<float> to_float(const std::vector<long double>& a, const char* what) {
  std::vector<float> out;
  for (long double v : a) {
    if (!(std::fabs(v) <= static_cast<long double>(std::numeric_limits<float>::max())))
      throw ExportError(fmt::format("a re-expanded {} coefficient overflows float", what));
    out.push_back(static_cast<float>(v));
  }
  return out;
}

std::vector<long double> widen(const std::vector<double>& c, long double scale = 1.0L) {
  std::vector<long double> out;
  for (double v : c) out.push_back(scale * static_cast<long double>(v));
  return out;
}

// Σ aⱼ·uʲ by Horner's rule from the top coefficient, as the generated C.
float horner(const std::vector<float>& a, float u) noexcept {
  if (a.empty()) return 0.0f;
  float q = a.back();
  for (std::size_t j = a.size() - 1; j-- > 0;) q = q * u + a[j];
  return q;
}

float offset(const FloatProgram& p, float input) noexcept {
  return p.kind == ThermometerKind::sensor ? input - static_cast<float>(p.input_ref) : input;
}

}  // namespace

FloatProgram make_float_program(const ExportModel& m) {
  validate(m);
  FloatProgram p;
  p.kind = m.kind;
  const double centre = 0.5 * (m.range_min + m.range_max);
  if (m.kind == ThermometerKind::sensor) {
    // The float code subtracts T_ref in float, so expand about that float value.
    p.input_ref = static_cast<double>(static_cast<float>(centre));
    p.x_ref = static_cast<long double>(p.input_ref);
    p.x_per_u = 1.0L;
    p.in_min = static_cast<float>(m.range_min);
    p.in_max = static_cast<float>(m.range_max);
  } else {
    p.input_ref = centre;
    const long double f_ref = centre;
    if (m.kind == ThermometerKind::frequency) {
      p.x_ref = (f_ref - m.f0_hz) / static_cast<long double>(m.k_hz_per_c);
      p.x_per_u = 1.0L / static_cast<long double>(m.k_hz_per_c);
    } else {
      p.x_ref = f_ref - m.freq_ref_hz;
      p.x_per_u = 1.0L;
    }
    p.in_min = static_cast<float>(m.range_min - centre);
    p.in_max = static_cast<float>(m.range_max - centre);
  }
  p.bias = to_float(reexpand(widen(m.bias_coefficients), p.x_ref, p.x_per_u), "bias");
  if (!m.scale_factor_ppm.empty())
    p.scale = to_float(reexpand(widen(m.scale_factor_ppm, 1e-6L), p.x_ref, p.x_per_u), "scale-factor");
  if (m.rate_term) {
    p.has_rate_term = true;
    p.tau_s = static_cast<float>(m.rate_term->filter_tau_s);
    // d·r = d·60·(x − xf)/tau = d·60·(dx/du)/tau · (u − uf)
    p.rate_gain = static_cast<float>(static_cast<long double>(m.rate_term->coefficient) * 60.0L * p.x_per_u /
                                     static_cast<long double>(m.rate_term->filter_tau_s));
  }
  return p;
}

float compensate_f32(const FloatProgram& p, float input, float rate) noexcept {
  const float u = offset(p, input);
  const float q = horner(p.bias, u);
  if (p.scale.empty()) return rate - q;
  const float s = horner(p.scale, u);
  return (rate - q) / (1.0f + s);
}

bool in_range_f32(const FloatProgram& p, float input) noexcept {
  return input >= p.in_min && input <= p.in_max;  // bounds in the input's terms
}

void init_rate_state_f32(const FloatProgram& p, FloatRateState& s, float dt_s) noexcept {
  s = FloatRateState{};
  s.beta = p.tau_s / (p.tau_s + dt_s);
}

float compensate_step_f32(const FloatProgram& p, FloatRateState& s, float input, float rate) noexcept {
  const float u = offset(p, input);
  if (!s.started) {
    s.started = 1;
    s.u_prev = u;
    s.lag = 0.0f;
  } else {
    s.lag = s.beta * (s.lag + (u - s.u_prev));
    s.u_prev = u;
  }
  const float term = p.rate_gain * s.lag;
  const float q = horner(p.bias, u);
  if (p.scale.empty()) return rate - q - term;
  const float sf = horner(p.scale, u);
  return (rate - q - term) / (1.0f + sf);
}

}  // namespace resotherm::firmware
