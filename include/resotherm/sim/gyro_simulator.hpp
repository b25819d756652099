#pragma once
// The gyro simulator (docs/simulator.md): chamber → thermal network → resonator
// temperature → eq. (6) frequency and eq. (12) bias, plus the random
// processes and the readouts. Streaming: one sample per next().
#include <cstddef>
#include <cstdint>

#include "resotherm/sim/noise_processes.hpp"
#include "resotherm/sim/random_source.hpp"
#include "resotherm/sim/resonator_physics.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/thermal_network.hpp"

namespace resotherm::sim {

// The resonator's own physics behind a gyro's measured figures. At soak the
// resonator sits self_heating_c above the chamber, so the paper's curves
// (against the chamber temperature Tc) are the physics at T = Tc + ΔTs:
//   f(T) = eq. (6) with βE chosen so that 5/2·α + 1/2·βE = k/f0 and f_ref so
//          that f(ΔTs) = f0;
//   q(T) = S(T − ΔTs), S the measured quadratic, factored into eq. (12).
struct GyroTruth {
  ResonatorPhysics resonator{};
  BiasPhysics bias{};
};
GyroTruth derive_truth(const GyroParameters& gyro);

struct SimSample {
  // Measured (the default columns, docs/cli-contract.md).
  double time_s = 0.0;
  double chamber_temp_c = 0.0;    // chamber air (its controller's reading)
  double case_temp_c = 0.0;       // the case sensor's reading
  double freq_hz = 0.0;           // PLL's frequency reading
  double rate_dph = 0.0;          // gyro output, °/h
  // Truth.
  double resonator_temp_c = 0.0;
  double true_case_temp_c = 0.0;
  double true_freq_hz = 0.0;      // eq. (6) at the resonator temperature
  double true_bias_dph = 0.0;     // eq. (12) at the resonator temperature
  double true_rate_dph = 0.0;     // input rotation rate
  // Extended terms (0 unless the scenario enables them).
  double die_temp_c = 0.0;            // die sensor reading (die_sensor.enabled)
  double true_die_temp_c = 0.0;       // the die sensor's lagged truth, before noise
  double ref_rate_dph = 0.0;          // rate table's reference rate (= true_rate_dph)
  double true_temp_rate_c_per_min = 0.0;  // dT/dt of the resonator, °C/min
  double true_scale_factor = 1.0;     // SF(T) at the resonator temperature
};

class GyroSimulator {
 public:
  GyroSimulator(const Scenario& scenario, std::uint64_t seed);

  std::size_t sample_count() const noexcept { return count_; }
  // The next sample; false after the last.
  bool next(SimSample& out);
  const GyroTruth& truth() const noexcept { return truth_; }

 private:
  Scenario scenario_;
  GyroTruth truth_;
  double dt_s_;
  std::size_t count_;
  std::size_t index_ = 0;
  ThermalNetwork thermal_;
  RandomSource arw_rng_, bi_rng_, rrw_rng_, pll_rng_, sensor_rng_;
  BiasInstability bias_instability_;
  RateRandomWalk rate_random_walk_;
  double white_sigma_dph_;
  double previous_chamber_c_ = 0.0;
  RandomSource die_rng_;
  FirstOrderLag die_lag_{};
  double previous_resonator_c_ = 0.0;
};

}  // namespace resotherm::sim
