#pragma once
// The thermal path chamber → case → resonator (docs/simulator.md). Each link is a
// first-order lag; the resonator also warms itself (drive power dissipated in
// vacuum), a steady rise above the case reached through its own lag.
#include <cmath>

namespace resotherm::sim {

// A first-order lag τ·dy/dt = u − y, advanced exactly for an input that is
// linear over the step (chamber profiles are piecewise linear): with
// a = e^(−Δt/τ) and slope s = (u1 − u0)/Δt,
//   y1 = u1 − s·τ + (y0 − u0 + s·τ)·a.
// For a constant input this is the zero-order-hold result y1 = u + (y0 − u)·a.
// The resonator's input (the case temperature) is taken as linear over a
// step; that costs O((Δt/τ)²), below 1e-7 of a change at Δt = 0.1 s, τ ≥ 60 s.
class FirstOrderLag {
 public:
  FirstOrderLag() = default;
  FirstOrderLag(double tau_s, double dt_s, double initial)
      : tau_s_(tau_s), dt_s_(dt_s), decay_(std::exp(-dt_s / tau_s)), y_(initial) {}

  // Advances one step from input u0 (at the step's start) to u1 (at its end).
  double step(double u0, double u1) noexcept {
    const double st = (u1 - u0) / dt_s_ * tau_s_;
    y_ = u1 - st + (y_ - u0 + st) * decay_;
    return y_;
  }
  double value() const noexcept { return y_; }
  double tau_s() const noexcept { return tau_s_; }

 private:
  double tau_s_ = 1.0;
  double dt_s_ = 1.0;
  double decay_ = 0.0;
  double y_ = 0.0;
};

struct ThermalParameters {
  double case_tau_s = 480.0;        // chamber air → case, s
  double resonator_tau_s = 1200.0;  // case → resonator in vacuum, s
  double self_heating_c = 0.6;      // steady resonator rise above the case when driven, °C
};

struct ThermalState {
  double case_temp_c = 0.0;
  double resonator_temp_c = 0.0;
};

// The two lags in cascade. The resonator's input is the case temperature
// plus the self-heating rise (the drive is on from t = 0).
class ThermalNetwork {
 public:
  ThermalNetwork() = default;
  // `warm`: start in equilibrium with the chamber (case = chamber, resonator
  // = chamber + self-heating); otherwise the resonator starts at the chamber
  // temperature and the drive's heat arrives through its lag (power-on).
  ThermalNetwork(const ThermalParameters& p, double dt_s, double chamber_temp_c, bool warm)
      : params_(p),
        case_(p.case_tau_s, dt_s, chamber_temp_c),
        resonator_(p.resonator_tau_s, dt_s, chamber_temp_c + (warm ? p.self_heating_c : 0.0)),
        previous_case_c_(chamber_temp_c) {}

  // One step of the chamber from t to t + Δt.
  ThermalState step(double chamber_from_c, double chamber_to_c) noexcept {
    const double case_c = case_.step(chamber_from_c, chamber_to_c);
    // The drive is on from t = 0 (at power-on its heat is a step into the
    // lag at t = 0, so the resonator's input is case + ΔTs throughout).
    const double u0 = previous_case_c_ + params_.self_heating_c;
    const double u1 = case_c + params_.self_heating_c;
    const double resonator_c = resonator_.step(u0, u1);
    previous_case_c_ = case_c;
    return {case_c, resonator_c};
  }
  ThermalState state() const noexcept { return {case_.value(), resonator_.value()}; }

 private:
  ThermalParameters params_{};
  FirstOrderLag case_{};
  FirstOrderLag resonator_{};
  double previous_case_c_ = 0.0;
};

}  // namespace resotherm::sim
