#include "resotherm/sim/gyro_simulator.hpp"

#include <cmath>

namespace resotherm::sim {

GyroTruth derive_truth(const GyroParameters& gyro) {
  const double dts = gyro.thermal.self_heating_c;
  GyroTruth t;
  // Frequency: the measured fractional slope k/f0 fixes 5/2·α + 1/2·βE
  // (eq. 7); α is the paper's, βE the one that makes eq. (6) match k. The
  // soaked resonator is ΔTs above the chamber, so f(ΔTs) is the measured f0.
  t.resonator.alpha_per_c = gyro.alpha_per_c;
  t.resonator.beta_e_per_c = effective_beta_e_per_c(gyro.k_hz_per_c, gyro.f0_hz, gyro.alpha_per_c);
  t.resonator.f_ref_hz = 1.0;
  t.resonator.f_ref_hz = gyro.f0_hz / t.resonator.frequency_hz(dts);
  // Bias: S(Tc) measured against the chamber is q(Tc + ΔTs), so
  // q(T) = S(T − ΔTs) = c2·T² + (c1 − 2c2ΔTs)·T + (c0 − c1ΔTs + c2ΔTs²).
  const auto& c = gyro.bias_coefficients_dph;
  const double q2 = c[2], q1 = c[1] - 2.0 * c[2] * dts, q0 = c[0] - c[1] * dts + c[2] * dts * dts;
  if (auto b = bias_physics_from_quadratic(q0, q1, q2)) t.bias = *b;
  return t;
}

namespace {
// Stream ids: one independent random stream per process.
enum Stream : std::uint64_t { arw_stream = 1, bi_stream, rrw_stream, pll_stream, sensor_stream, die_stream };
}  // namespace

GyroSimulator::GyroSimulator(const Scenario& scenario, std::uint64_t seed)
    : scenario_(scenario),
      truth_(derive_truth(scenario.gyro)),
      dt_s_(1.0 / scenario.rate_hz),
      count_(static_cast<std::size_t>(std::floor(scenario.duration_s * scenario.rate_hz + 1e-9)) + 1),
      thermal_(scenario.gyro.thermal, dt_s_, scenario.chamber.temperature_c(0.0), scenario.start_warm),
      arw_rng_(RandomSource::stream(seed, arw_stream)),
      bi_rng_(RandomSource::stream(seed, bi_stream)),
      rrw_rng_(RandomSource::stream(seed, rrw_stream)),
      pll_rng_(RandomSource::stream(seed, pll_stream)),
      sensor_rng_(RandomSource::stream(seed, sensor_stream)),
      bias_instability_(scenario.gyro.noise.bias_instability, dt_s_, bi_rng_),
      rate_random_walk_(scenario.gyro.noise.rrw_dph_rt_h, dt_s_),
      white_sigma_dph_(white_sample_sigma_dph(scenario.gyro.noise.arw_deg_rt_h, scenario.rate_hz)),
      previous_chamber_c_(scenario.chamber.temperature_c(0.0)),
      die_rng_(RandomSource::stream(seed, die_stream)),
      die_lag_(scenario.gyro.die_sensor.tau_s, dt_s_, thermal_.state().resonator_temp_c),
      previous_resonator_c_(thermal_.state().resonator_temp_c) {}

bool GyroSimulator::next(SimSample& out) {
  if (index_ >= count_) return false;
  const auto& noise = scenario_.gyro.noise;
  // Time as i/R (not a running sum) so that 0.1 s steps print as short decimals.
  const double t = static_cast<double>(index_) / scenario_.rate_hz;
  const double chamber_c = scenario_.chamber.temperature_c(t);
  const ThermalState th = index_ == 0 ? thermal_.state() : thermal_.step(previous_chamber_c_, chamber_c);
  previous_chamber_c_ = chamber_c;

  out.time_s = t;
  out.chamber_temp_c = chamber_c;
  out.resonator_temp_c = th.resonator_temp_c;
  out.true_case_temp_c = th.case_temp_c;
  out.true_freq_hz = truth_.resonator.frequency_hz(th.resonator_temp_c);
  out.true_bias_dph = truth_.bias.bias_dph(th.resonator_temp_c);
  out.true_rate_dph = scenario_.gyro.input_rate_dph;
  const GyroParameters& g = scenario_.gyro;
  // The extended terms, each only when enabled (the plain scenarios' samples stay bit-identical).
  const double u_c = th.case_temp_c + g.thermal.self_heating_c;
  out.true_temp_rate_c_per_min = 60.0 * (u_c - th.resonator_temp_c) / g.thermal.resonator_tau_s;
  if (g.gradient_dph_per_c_per_min != 0.0) out.true_bias_dph += g.gradient_dph_per_c_per_min * out.true_temp_rate_c_per_min;
  if (!scenario_.rate_table.rates_dph.empty()) {
    out.true_rate_dph = scenario_.rate_table.rate_dph(t);
    out.ref_rate_dph = out.true_rate_dph;
  }
  double sensed_rate_dph = out.true_rate_dph;
  const auto& sf = g.scale_factor_ppm;
  if (sf[0] != 0.0 || sf[1] != 0.0 || sf[2] != 0.0) {
    const double T = th.resonator_temp_c;
    out.true_scale_factor = 1.0 + 1e-6 * (sf[0] + T * (sf[1] + T * sf[2]));
    sensed_rate_dph *= out.true_scale_factor;
  }
  if (g.die_sensor.enabled) {
    out.true_die_temp_c = index_ == 0 ? die_lag_.value() : die_lag_.step(previous_resonator_c_, th.resonator_temp_c);
    out.die_temp_c = quantize(out.true_die_temp_c + g.die_sensor.sigma_c * die_rng_.normal(), g.die_sensor.counts_per_c);
  }
  previous_resonator_c_ = th.resonator_temp_c;

  const double random_dph = white_sigma_dph_ * arw_rng_.normal() + bias_instability_.step(bi_rng_) +
                            rate_random_walk_.step(rrw_rng_);
  out.rate_dph = quantize(sensed_rate_dph + out.true_bias_dph + random_dph, noise.rate_counts_per_dph);
  out.freq_hz = quantize(out.true_freq_hz + noise.pll_sigma_hz * pll_rng_.normal(), noise.freq_counts_per_hz);
  out.case_temp_c = quantize(th.case_temp_c + noise.case_sensor_sigma_c * sensor_rng_.normal(),
                             noise.case_sensor_counts_per_c);
  ++index_;
  return true;
}

}  // namespace resotherm::sim
