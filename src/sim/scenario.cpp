#include "resotherm/sim/scenario.hpp"

#include <cmath>

#include "resotherm/sim/gyro_simulator.hpp"

namespace resotherm::sim {

namespace {

constexpr double hour_s = 3600.0;

// Seed paper §3.1: the chamber set to −10 °C and read 1.5 h later, then
// 0, 10, …, 50 °C the same way. Assumed: the log starts with the gyro
// soaked at −10 °C (pre-conditioned; from room temperature a 30 °C step does
// not settle within 1.5 h with a 20 min resonator lag), and the chamber
// ramps at 1 °C/min, a common rate.
Scenario paper_chamber() {
  Scenario s;
  s.name = "paper-chamber";
  s.description = "seed paper §3.1: chamber -10..50 degC every 10 degC, 1.5 h soak each (gyro pre-soaked at -10 degC)";
  s.rate_hz = 1.0;
  s.chamber = stepped_profile(-10.0, {-10.0, 0.0, 10.0, 20.0, 30.0, 40.0, 50.0}, 1.0, 1.5 * hour_s, &s.plateaus);
  s.duration_s = s.chamber.end_time_s();
  return s;
}

// Seed paper §3.3: a 6 h static test at room temperature (GJB method). The
// room's slow drift (+0.22 °C over 6 h plus a sinusoidal air-conditioning swing
// of ±0.04 °C) is assumed, chosen so that the uncompensated bias stability
// comes out near the paper's 3 °/h.
Scenario paper_static() {
  Scenario s;
  s.name = "paper-static";
  s.description = "seed paper §3.3: 6 h static test in a room drifting slowly around 20 degC";
  s.rate_hz = 10.0;
  std::vector<ProfilePoint> room;
  constexpr double pi = 3.14159265358979323846;
  for (int i = 0; i <= 48; ++i) {  // every 7.5 min, linear in between
    const double t = i * 450.0;
    room.push_back({t, 20.0 + 0.22 * t / (6.0 * hour_s) + 0.04 * std::sin(2.0 * pi * t / (1.5 * hour_s))});
  }
  s.chamber = ChamberProfile(std::move(room));
  s.duration_s = 6.0 * hour_s;
  return s;
}

// Not in the paper: the open claim (a case sensor lags the resonator)
// measured. The ambient swings 20 → 30 → 10 → 20 °C at 10 °C/h, slow
// enough for a vehicle or an outdoor enclosure, fast enough that the
// resonator (τ = 20 min behind the case) trails the case by a few kelvin.
Scenario ambient_swing() {
  Scenario s;
  s.name = "ambient-swing";
  s.description = "changing ambient 20 -> 30 -> 10 -> 20 degC at 10 degC/h (resonator lags the case)";
  s.rate_hz = 1.0;
  s.chamber = ChamberProfile({{0.0, 20.0}, {1.0 * hour_s, 30.0}, {3.0 * hour_s, 10.0}, {4.0 * hour_s, 20.0},
                              {6.0 * hour_s, 20.0}});
  s.duration_s = 6.0 * hour_s;
  return s;
}

// Not in the paper: power-on in a constant room. The drive's heat warms
// the resonator by the self-heating rise through its lag; the case (and a
// sensor on it) never sees it.
Scenario power_on() {
  Scenario s;
  s.name = "power-on";
  s.description = "power-on at a constant 20 degC: self-heating the case sensor cannot see";
  s.rate_hz = 1.0;
  s.chamber = ChamberProfile({{0.0, 20.0}, {3.0 * hour_s, 20.0}});
  s.duration_s = 3.0 * hour_s;
  s.start_warm = false;
  return s;
}


// --- The logs real gyros produce (docs/simulator.md, "Extended
// scenarios"). All assumed, none from the paper.

// The two-stage lag: chamber → case 8 min, case →
// resonator 25 min.
ThermalParameters lag_8_25() {
  ThermalParameters t;
  t.case_tau_s = 480.0;
  t.resonator_tau_s = 1500.0;
  return t;
}

// A ramp-only chamber log (what PX4/ArduPilot users record): −10 → 50 °C at
// 0.5 °C/min, back at 1 °C/min, up at 1 °C/min, down at 0.5 °C/min, no
// holds; the paper gyro with the 8/25 min lag and a thermal-gradient bias
// of 20 °/h per °C/min.
Scenario ramp_chamber() {
  Scenario s;
  s.name = "ramp-chamber";
  s.description = "ramp-only chamber -10..50 degC at 0.5 and 1 degC/min, lags 8 + 25 min, dT/dt bias term";
  s.rate_hz = 1.0;
  s.gyro.thermal = lag_8_25();
  s.gyro.gradient_dph_per_c_per_min = 20.0;
  s.chamber = ChamberProfile({{0.0, -10.0}, {7200.0, 50.0}, {10800.0, -10.0}, {14400.0, 50.0}, {21600.0, -10.0}});
  s.duration_s = s.chamber.end_time_s();
  return s;
}

// The validation run for ramp-chamber's gyro: a changing ambient 10 → 30 →
// 5 → 20 °C at 0.25–0.4 °C/min, then held, 4 h at 5 Hz.
Scenario ramp_validation() {
  Scenario s = ramp_chamber();
  s.name = "ramp-validation";
  s.description = "validation run: ambient 10 -> 30 -> 5 -> 20 degC at 0.25-0.4 degC/min, 4 h at 5 Hz";
  s.rate_hz = 5.0;
  s.chamber = ChamberProfile({{0.0, 10.0}, {4800.0, 30.0}, {8550.0, 5.0}, {12150.0, 20.0}, {14400.0, 20.0}});
  s.duration_s = s.chamber.end_time_s();
  return s;
}

// A MEMS IMU (consumer class, °/s output, 16-bit ±250 °/s: 1/131 °/s per
// count) whose only thermometer is its die sensor. The "resonator" is the
// MEMS die here: case 5 min, die 2 min behind it, 1.5 °C self-heating; the
// die sensor lags the die by 20 s, 0.03 °C noise, 1/128 °C resolution.
// Bias 0.15 °/s + 0.007 °/s/°C − 8e-5 °/s/°C². Chamber −10 → 60 → −10 °C at
// 1 °C/min with 20 min holds at the ends, 5 Hz.
Scenario mems_die_sensor() {
  Scenario s;
  s.name = "mems-die-sensor";
  s.description = "MEMS IMU, rate in deg/s, die sensor only: chamber -10..60 degC ramps at 1 degC/min, 5 Hz";
  s.rate_hz = 5.0;
  s.rate_unit = core::RateUnit::deg_per_s;
  s.frequency_output = false;
  GyroParameters& g = s.gyro;
  g.bias_coefficients_dph = {540.0, 25.2, -0.288};
  g.thermal = {300.0, 120.0, 1.5};
  g.noise.arw_deg_rt_h = 0.25;
  g.noise.bias_instability.b_dph = 6.0;
  g.noise.bias_instability.tc_min_s = 1.0;
  g.noise.bias_instability.tc_max_s = 300.0;
  g.noise.rrw_dph_rt_h = 2.0;
  g.noise.rate_counts_per_dph = 131.0 / 3600.0;
  g.die_sensor.enabled = true;
  s.chamber = ChamberProfile({{0.0, -10.0}, {1200.0, -10.0}, {5400.0, 60.0}, {6600.0, 60.0}, {10800.0, -10.0},
                              {12000.0, -10.0}});
  s.duration_s = s.chamber.end_time_s();
  return s;
}

// A rate table in a chamber: 0, ±10, ±50 °/s, 120 s each, cycled, while the
// chamber ramps −10 → 50 → −10 °C at 0.25 °C/min (8 h at 1 Hz). The paper
// gyro with the 8/25 min lag and a scale factor 40 ppm + 1.5 ppm/°C −
// 0.02 ppm/°C² against its resonator temperature.
Scenario rate_table() {
  Scenario s;
  s.name = "rate-table";
  s.description = "rate table 0, +-10, +-50 deg/s (120 s each) in a chamber ramping -10..50 degC at 0.25 degC/min";
  s.rate_hz = 1.0;
  s.gyro.thermal = lag_8_25();
  s.gyro.scale_factor_ppm = {40.0, 1.5, -0.02};
  s.rate_table.rates_dph = {0.0, 36000.0, -36000.0, 180000.0, -180000.0};
  s.rate_table.segment_s = 120.0;
  s.chamber = ChamberProfile({{0.0, -10.0}, {14400.0, 50.0}, {28800.0, -10.0}});
  s.duration_s = s.chamber.end_time_s();
  return s;
}

// Three resonator gyros (x, y, z) in one block, one frequency per axis:
// each its own thermometer and bias polynomial, the same chamber and thermal
// path; ramp-chamber's profile without the gradient term.
Scenario three_axis() {
  Scenario s = ramp_chamber();
  s.name = "three-axis";
  s.description = "three resonator axes x, y, z (own k, f0, bias each; freq_x/y/z_hz), ramp-chamber profile";
  s.gyro.gradient_dph_per_c_per_min = 0.0;
  GyroParameters y = s.gyro, z = s.gyro;
  y.k_hz_per_c = 0.0612;
  y.f0_hz = 3912.806;
  y.bias_coefficients_dph = {-220.0, 14.5, 0.12};
  z.k_hz_per_c = -0.0488;
  z.f0_hz = 3779.12;
  z.bias_coefficients_dph = {610.0, -8.2, 0.31};
  s.extra_axes = {y, z};
  return s;
}

}  // namespace

std::vector<std::string> scenario_names() {
  return {"paper-chamber", "paper-static",    "ambient-swing", "power-on",
          "ramp-chamber",  "ramp-validation", "mems-die-sensor", "rate-table", "three-axis"};
}

std::optional<Scenario> find_scenario(std::string_view name) {
  if (name == "paper-chamber") return paper_chamber();
  if (name == "paper-static") return paper_static();
  if (name == "ambient-swing") return ambient_swing();
  if (name == "power-on") return power_on();
  if (name == "ramp-chamber") return ramp_chamber();
  if (name == "ramp-validation") return ramp_validation();
  if (name == "mems-die-sensor") return mems_die_sensor();
  if (name == "rate-table") return rate_table();
  if (name == "three-axis") return three_axis();
  return std::nullopt;
}

Scenario with_profile(Scenario base, ChamberProfile profile, std::string profile_name) {
  base.description = "chamber profile from " + profile_name + ", gyro and rate of " + base.name;
  base.name += "+profile";
  base.duration_s = profile.end_time_s();
  base.chamber = std::move(profile);
  base.plateaus.clear();
  return base;
}

std::vector<ScenarioParameter> describe(const Scenario& s) {
  const GyroParameters& g = s.gyro;
  const GyroTruth truth = derive_truth(g);
  const NoiseSettings& n = g.noise;
  std::vector<ScenarioParameter> p{
      {"duration_s", s.duration_s, "s", s.name.rfind("paper", 0) == 0 ? "paper" : "assumed"},
      {"rate_hz", s.rate_hz, "Hz", "assumed"},
      {"start_warm", s.start_warm ? 1.0 : 0.0, "bool", "assumed"},
      {"profile_points", static_cast<double>(s.chamber.points().size()), "breakpoints", "see docs/simulator.md"},
      {"k_hz_per_c", g.k_hz_per_c, "Hz/degC", "paper eq. (18)"},
      {"f0_hz", g.f0_hz, "Hz", "paper §3.1: 3836.9354 Hz at -10 degC + 10 k"},
      {"alpha_per_c", g.alpha_per_c, "1/degC", "paper §2.1"},
      {"beta_e_per_c", truth.resonator.beta_e_per_c, "1/degC", "derived: eq. (7) slope = k/f0"},
      {"f_ref_hz", truth.resonator.f_ref_hz, "Hz", "derived: eq. (6) f(self-heating) = f0"},
      {"bias_c0_dph", g.bias_coefficients_dph[0], "deg/h", "paper eq. (19)"},
      {"bias_c1_dph_per_c", g.bias_coefficients_dph[1], "deg/h/degC", "paper eq. (19)"},
      {"bias_c2_dph_per_c2", g.bias_coefficients_dph[2], "deg/h/degC^2", "paper eq. (19)"},
      {"bias_q0_dph", truth.bias.q0_dph, "deg/h", "derived: eq. (12) factors of eq. (19) shifted by self-heating"},
      {"bias_gamma1_per_c", truth.bias.gamma1_per_c, "1/degC", "derived"},
      {"bias_gamma2_per_c", truth.bias.gamma2_per_c, "1/degC", "derived"},
      {"input_rate_dph", g.input_rate_dph, "deg/h", "assumed (static)"},
      {"case_tau_s", g.thermal.case_tau_s, "s", "assumed"},
      {"resonator_tau_s", g.thermal.resonator_tau_s, "s", "assumed (paper §1: resonator in vacuum lags the case)"},
      {"self_heating_c", g.thermal.self_heating_c, "degC", "assumed (paper §1: vibration heating)"},
      {"arw_deg_rt_h", n.arw_deg_rt_h, "deg/sqrt(h)", "assumed (gives the paper's ~1 deg/h after)"},
      {"bias_instability_dph", n.bias_instability.b_dph, "deg/h", "assumed"},
      {"bi_tc_min_s", n.bias_instability.tc_min_s, "s", "assumed"},
      {"bi_tc_max_s", n.bias_instability.tc_max_s, "s", "assumed"},
      {"bi_terms", static_cast<double>(n.bias_instability.terms), "Gauss-Markov terms", "assumed"},
      {"rrw_dph_rt_h", n.rrw_dph_rt_h, "deg/h/sqrt(h)", "assumed"},
      {"rate_resolution_dph", 1.0 / n.rate_counts_per_dph, "deg/h", "assumed"},
      {"pll_sigma_hz", n.pll_sigma_hz, "Hz", "assumed (paper: fit residual <= 0.01 Hz)"},
      {"freq_resolution_hz", 1.0 / n.freq_counts_per_hz, "Hz", "paper §3.1 prints 0.1 mHz"},
      {"case_sensor_sigma_c", n.case_sensor_sigma_c, "degC", "assumed (digital sensor class)"},
      {"case_sensor_resolution_c", 1.0 / n.case_sensor_counts_per_c, "degC", "assumed (digital sensor class)"},
  };
  if (s.extended()) {
    p.push_back({"gradient_dph_per_c_per_min", g.gradient_dph_per_c_per_min, "deg/h per degC/min", "assumed"});
    p.push_back({"scale_factor_s0_ppm", g.scale_factor_ppm[0], "ppm", "assumed"});
    p.push_back({"scale_factor_s1_ppm_per_c", g.scale_factor_ppm[1], "ppm/degC", "assumed"});
    p.push_back({"scale_factor_s2_ppm_per_c2", g.scale_factor_ppm[2], "ppm/degC^2", "assumed"});
    p.push_back({"die_sensor", g.die_sensor.enabled ? 1.0 : 0.0, "bool", "assumed"});
    if (g.die_sensor.enabled) {
      p.push_back({"die_sensor_tau_s", g.die_sensor.tau_s, "s", "assumed"});
      p.push_back({"die_sensor_sigma_c", g.die_sensor.sigma_c, "degC", "assumed"});
      p.push_back({"die_sensor_resolution_c", 1.0 / g.die_sensor.counts_per_c, "degC", "assumed"});
    }
    p.push_back({"rate_table_levels", static_cast<double>(s.rate_table.rates_dph.size()), "rates", "assumed"});
    if (!s.rate_table.rates_dph.empty())
      p.push_back({"rate_table_segment_s", s.rate_table.segment_s, "s", "assumed"});
    p.push_back({"rate_unit_dps", s.rate_unit == core::RateUnit::deg_per_s ? 1.0 : 0.0, "bool (0: deg/h)", "assumed"});
    p.push_back({"axes", static_cast<double>(1 + s.extra_axes.size()), "axes", "assumed"});
  }
  return p;
}

}  // namespace resotherm::sim
