#pragma once
// Named simulation scenarios (docs/simulator.md) and every parameter they set. What
// the seed paper fixes and what is assumed is documented in docs/simulator.md;
// the values live here and nowhere else.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "resotherm/core/rate_unit.hpp"
#include "resotherm/sim/chamber_profile.hpp"
#include "resotherm/sim/noise_processes.hpp"
#include "resotherm/sim/thermal_network.hpp"

namespace resotherm::sim {

// Random processes and readout of one gyro. Rates in °/h.
struct NoiseSettings {
  double arw_deg_rt_h = 0.04;              // angle random walk N, °/√h
  BiasInstabilityParameters bias_instability{};
  double rrw_dph_rt_h = 0.1;               // rate random walk K, °/h/√h
  double rate_counts_per_dph = 1000.0;     // rate output resolution 0.001 °/h
  double pll_sigma_hz = 1.0e-3;            // PLL frequency noise per sample, Hz (1σ)
  double freq_counts_per_hz = 1.0e4;       // frequency resolution 0.1 mHz
  double case_sensor_sigma_c = 0.005;      // case sensor noise per sample, °C (1σ)
  double case_sensor_counts_per_c = 128.0; // case sensor resolution 1/128 °C
};

// A temperature sensor on the die (MEMS IMUs, PX4/ArduPilot logs): the
// resonator (die) temperature through a first-order lag, white noise and a
// resolution. Off unless enabled.
struct DieSensorParameters {
  bool enabled = false;
  double tau_s = 20.0;          // sensor behind the die, s
  double sigma_c = 0.03;        // noise per sample, °C (1σ)
  double counts_per_c = 128.0;  // resolution 1/128 °C
};

// One gyro as a test engineer would specify it. The thermometer and the bias
// curve are the seed paper's *measured* ones (eqs. 18–19, against the chamber
// temperature at soak); the simulator derives the resonator's own physics
// (eq. 6, eq. 12) from them, accounting for self-heating (gyro_simulator.hpp).
struct GyroParameters {
  double k_hz_per_c = 0.0536;    // measured slope, eq. (18)
  double f0_hz = 3837.4714;      // measured f at 0 °C: 3836.9354 Hz at −10 °C plus 10·k
  double alpha_per_c = 6.2e-6;   // thermal expansion α (paper §2.1); βE is derived from k
  std::array<double, 3> bias_coefficients_dph{1469.5, -36.92, -0.25};  // eq. (19): c0, c1, c2
  double input_rate_dph = 0.0;   // true rotation rate (static tests: 0)
  ThermalParameters thermal{};
  NoiseSettings noise{};
  // Extended terms (all off by default, so the plain scenarios are unchanged):
  // a bias term proportional to the resonator's rate of temperature change,
  // g·dT/dt (a thermal gradient across it), °/h per °C/min. For the lag
  // τ·dT/dt = u − T it is g·60·(u − T)/τ: the gradient between its input
  // (case + self-heating) and itself, so no numerical derivative is needed.
  double gradient_dph_per_c_per_min = 0.0;
  // Scale factor against the resonator temperature: the output carries
  // SF(T)·Ω with SF = 1 + 1e-6·(s0 + s1·T + s2·T²), ppm, ppm/°C, ppm/°C².
  std::array<double, 3> scale_factor_ppm{0.0, 0.0, 0.0};
  DieSensorParameters die_sensor{};
};

// A rate table stepping through `rates_dph`, each held `segment_s`, cycled
// for the whole run (the input rate Ω and the reference column).
struct RateTable {
  std::vector<double> rates_dph;
  double segment_s = 120.0;
  double rate_dph(double time_s) const noexcept;
};

struct Scenario {
  std::string name;
  std::string description;
  double duration_s = 0.0;
  double rate_hz = 10.0;           // samples per second
  ChamberProfile chamber;
  std::vector<Soak> plateaus;   // nominal soak plateaus, if the profile is stepped
  bool start_warm = true;          // start in thermal equilibrium, drive already on
  GyroParameters gyro{};
  // Extensions; their defaults leave a plain scenario unchanged.
  RateTable rate_table{};          // non-empty rates: Ω from the table, a reference column
  core::RateUnit rate_unit = core::RateUnit::deg_per_h;  // of the rate columns written (any known unit)
  bool frequency_output = true;    // false: no frequency columns (a MEMS IMU has none)
  // Further axes (y, z, ...) beside `gyro` (x): each its own gyro, same chamber
  // and thermal path. shared_frequency: one frequency column (axis x's) for all.
  std::vector<GyroParameters> extra_axes;
  bool shared_frequency = false;
  // The writer needs the extended columns (simulate_table) rather than the plain ten.
  bool extended() const noexcept {
    return !rate_table.rates_dph.empty() || rate_unit != core::RateUnit::deg_per_h || !frequency_output || !extra_axes.empty() ||
           gyro.die_sensor.enabled || gyro.gradient_dph_per_c_per_min != 0.0 || gyro.scale_factor_ppm[0] != 0.0 ||
           gyro.scale_factor_ppm[1] != 0.0 || gyro.scale_factor_ppm[2] != 0.0;
  }
};

// A parameter as --list and the docs show it.
struct ScenarioParameter {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string source;  // "paper eq. (18)", "assumed", "derived"
};

std::vector<std::string> scenario_names();
std::optional<Scenario> find_scenario(std::string_view name);
std::vector<ScenarioParameter> describe(const Scenario& scenario);

// The scenario's gyro and rate under another chamber profile (a CSV of
// time and temperature): duration = the profile's last time.
Scenario with_profile(Scenario base, ChamberProfile profile, std::string profile_name);

}  // namespace resotherm::sim
