#include "resotherm/firmware/export_model.hpp"

#include <cmath>

namespace resotherm::firmware {

void validate(const ExportModel& m) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (m.kind == ThermometerKind::frequency && (!finite(m.k_hz_per_c) || m.k_hz_per_c == 0.0 || !finite(m.f0_hz)))
    throw ExportError("the frequency thermometer needs a finite non-zero k_hz_per_c and a finite f0_hz");
  if (m.kind == ThermometerKind::none && !finite(m.freq_ref_hz))
    throw ExportError("thermometer kind none needs a finite freq_ref_hz");
  for (double c : m.bias_coefficients)
    if (!finite(c)) throw ExportError("a bias coefficient is not finite");
  for (double s : m.scale_factor_ppm)
    if (!finite(s)) throw ExportError("a scale-factor coefficient is not finite");
  if (m.rate_term && (!finite(m.rate_term->coefficient) || !(m.rate_term->filter_tau_s > 0.0) ||
                      !finite(m.rate_term->filter_tau_s)))
    throw ExportError("the rate term needs a finite coefficient and filter_tau_s > 0");
  if (!finite(m.range_min) || !finite(m.range_max) || !(m.range_min < m.range_max))
    throw ExportError("the calibrated range is empty or not finite");
}

}  // namespace resotherm::firmware
