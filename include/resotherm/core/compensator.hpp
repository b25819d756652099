#pragma once
// The per-sample compensator of seed paper eq. (17), generalised by the
// model's terms (docs/model-format.md):
//   x   = T̂ = (f − f0)/k  |  T_sensor  |  f − freq_ref_hz   (thermometer kind)
//   r   = dx/dt by the causal estimator (temperature_rate.hpp), x-unit/min
//   out = (S − q(x) − d·r) / SF(x),  q(x) = Σ cᵢ·xⁱ,  SF(x) = 1 + 1e-6·Σ sᵢ·xⁱ
// With only a thermometer and a bias this is eq. (17): S_out = S − q(T̂).
// Header-only, allocation-free, exception-free, for float and double: what
// firmware embeds. In float, f ≈ 4 kHz carries an ulp of 2.4e-4 Hz, i.e.
// T̂ to about 5 mK at k = 0.05 Hz/°C; use double where that matters.
#include "resotherm/core/bias_polynomial.hpp"
#include "resotherm/core/scale_factor.hpp"
#include "resotherm/core/temperature_rate.hpp"
#include "resotherm/core/thermometer.hpp"

namespace resotherm::core {

// The bias's temperature-rate term d·r (thermal gradients, heating/cooling).
template <typename Scalar>
struct RateTerm {
  Scalar coefficient{};   // d, rate unit per (x-unit/min); 0: no term
  Scalar filter_tau_s{};  // τ of the causal estimator, s
  constexpr bool active() const noexcept { return coefficient != Scalar(0) && filter_tau_s > Scalar(0); }
};

template <typename Scalar, std::size_t Capacity = 8>
struct CompensationModel {
  Thermometer<Scalar> thermometer{};
  BiasPolynomial<Scalar, Capacity> bias{};
  // Frequency range the calibration covered, Hz. Outside it the model is
  // extrapolated: still applied, but flagged.
  Scalar freq_min_hz{};
  Scalar freq_max_hz{};
  RateTerm<Scalar> rate_term{};
  ScaleFactorPolynomial<Scalar, 4> scale_factor{};
  // The same range on the thermometer variable x (°C, or Hz for kind none).
  // Kind sensor judges the range on x (there may be no frequency); the other
  // kinds on f as before. Also the interval clamping limits x to.
  Scalar x_min{};
  Scalar x_max{};
};

template <typename Scalar>
struct CompensatedSample {
  Scalar rate{};           // compensated rate, the input rate's unit
  Scalar temp_c{};         // T̂ (kind frequency) or T_sensor (kind sensor), °C; 0 for kind none
  Scalar bias{};           // q(x) + d·r that was removed
  bool in_range = true;    // thermometer inside the calibrated range
  Scalar x{};              // thermometer variable used (after clamping)
  Scalar temp_rate{};      // r, x-unit/min (0 without a rate term)
  Scalar scale_factor{1};  // SF(x) divided out
};

// What to do with x outside [x_min, x_max]: apply the polynomials there
// (extrapolate) or hold x at the nearer end (clamp). Either way it counts.
enum class OutOfRangePolicy { extrapolate, clamp };

template <typename Scalar, std::size_t Capacity = 8>
class Compensator {
 public:
  constexpr explicit Compensator(const CompensationModel<Scalar, Capacity>& model,
                                 OutOfRangePolicy policy = OutOfRangePolicy::extrapolate) noexcept
      : model_(model), policy_(policy) {}

  // Eq. (17) for one sample (frequency thermometer); counts samples outside
  // the calibrated range. A rate term needs Δt: use the overload with dt_s.
  constexpr CompensatedSample<Scalar> operator()(Scalar freq_hz, Scalar rate) noexcept {
    return apply(freq_hz, Scalar(0), rate, Scalar(0));
  }
  // With the sample interval Δt (s) since the previous sample, for the rate term.
  constexpr CompensatedSample<Scalar> operator()(Scalar freq_hz, Scalar rate, Scalar dt_s) noexcept {
    return apply(freq_hz, Scalar(0), rate, dt_s);
  }
  // The general form: frequency (Hz, unused by kind sensor), sensor
  // temperature (°C, used by kind sensor only), rate, Δt (s; 0 on the first
  // sample or when unknown, then the estimator does not advance).
  constexpr CompensatedSample<Scalar> apply(Scalar freq_hz, Scalar sensor_c, Scalar rate, Scalar dt_s) noexcept {
    CompensatedSample<Scalar> out;
    const auto& th = model_.thermometer;
    Scalar x = th.variable(freq_hz, sensor_c);
    if (th.kind == ThermometerKind::sensor) {
      out.in_range = x >= model_.x_min && x <= model_.x_max;
    } else {
      out.in_range = freq_hz >= model_.freq_min_hz && freq_hz <= model_.freq_max_hz;
    }
    // The rate sees the measured x, not the clamped one (clamping holds q, not time).
    if (model_.rate_term.active()) out.temp_rate = rate_.update(x, dt_s, model_.rate_term.filter_tau_s);
    if (!out.in_range) {
      ++out_of_range_;
      if (policy_ == OutOfRangePolicy::clamp && model_.x_max >= model_.x_min)
        x = x < model_.x_min ? model_.x_min : (x > model_.x_max ? model_.x_max : x);
    }
    out.x = x;
    out.temp_c = th.kind == ThermometerKind::none ? Scalar(0) : x;
    out.bias = model_.bias(x) + model_.rate_term.coefficient * out.temp_rate;
    out.scale_factor = model_.scale_factor(x);
    out.rate = (rate - out.bias) / out.scale_factor;
    ++samples_;
    return out;
  }

  constexpr unsigned long long samples() const noexcept { return samples_; }
  constexpr unsigned long long out_of_range() const noexcept { return out_of_range_; }
  constexpr const CompensationModel<Scalar, Capacity>& model() const noexcept { return model_; }
  constexpr const TemperatureRateEstimator<Scalar>& rate_state() const noexcept { return rate_; }

 private:
  CompensationModel<Scalar, Capacity> model_;
  OutOfRangePolicy policy_ = OutOfRangePolicy::extrapolate;
  TemperatureRateEstimator<Scalar> rate_{};
  unsigned long long samples_ = 0;
  unsigned long long out_of_range_ = 0;
};

}  // namespace resotherm::core
