#pragma once
// The causal temperature-rate estimator of the model's rate term (docs/model-format.md), the
// same code in calib, core and firmware. State: the filtered thermometer
// variable xf, an exponential moving average of time constant τ:
//   first sample:  xf = x, r = 0
//   then:          α = Δt/(τ + Δt);  xf += α·(x − xf);  r = 60·(x − xf)/τ
// r is in x-unit per minute. On a steady ramp x = a·t the EMA settles to lag
// x by exactly a·τ, so r = 60·a: the slope per minute, without a delay line.
// Header-only, no allocation, no exceptions, float or double.

namespace resotherm::core {

template <typename Scalar>
struct TemperatureRateEstimator {
  Scalar filtered{};     // xf, x-unit
  bool started = false;  // false until the first sample

  // One sample x taken dt_s after the previous one; returns r, x-unit/min.
  // τ ≤ 0 (no filter) or a non-positive Δt after the first sample gives 0.
  constexpr Scalar update(Scalar x, Scalar dt_s, Scalar tau_s) noexcept {
    if (!started) {
      started = true;
      filtered = x;
      return Scalar(0);
    }
    if (!(tau_s > Scalar(0))) {
      filtered = x;
      return Scalar(0);
    }
    if (dt_s > Scalar(0)) {
      const Scalar alpha = dt_s / (tau_s + dt_s);
      filtered += alpha * (x - filtered);
    }
    return Scalar(60) * (x - filtered) / tau_s;
  }
  constexpr void reset() noexcept {
    filtered = Scalar(0);
    started = false;
  }
};

}  // namespace resotherm::core
