#pragma once
// A small gyro for the report tests (the simulator is another module): the
// paper's thermometer and bias (eqs. (18)–(19)), a resonator that lags the
// chamber, a case sensor that lags less, white rate noise. Deterministic.
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "support/cli.hpp"

namespace resotherm::test {

inline constexpr double fixture_k_hz_per_c = 0.0536;
inline constexpr double fixture_f0_hz = 3837.47;
inline double fixture_bias_dph(double t_c) { return 1469.5 - 36.92 * t_c - 0.25 * t_c * t_c; }

inline void append(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  out += buf;
}

// Chamber log: steps −10…50 °C, ramp then soak, one sample every 2 s.
inline std::string fixture_chamber_csv() {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> freq_noise(0.0, 2e-4), rate_noise(0.0, 3.0);
  std::string out = "time_s,chamber_temp_c,freq_hz,rate_dph\n";
  const double dt = 2.0;
  double resonator = -10.0, chamber = -10.0, t = 0.0;
  for (int setpoint = -10; setpoint <= 50; setpoint += 10) {
    const double from = chamber;
    for (int i = 0; i < 1200; ++i, t += dt) {  // 10 min ramp, then 30 min soak
      chamber = i < 300 ? from + (setpoint - from) * (i + 1) / 300.0 : setpoint;
      resonator += dt / 300.0 * (chamber - resonator);
      append(out, t), out += ',', append(out, chamber), out += ',';
      append(out, fixture_f0_hz + fixture_k_hz_per_c * resonator + freq_noise(rng)), out += ',';
      append(out, fixture_bias_dph(resonator) + rate_noise(rng)), out += '\n';
    }
  }
  return out;
}

// A static run of `samples` at `rate_hz`: ambient ±3 °C over 4 h, self-heating,
// with the case sensor and the truth columns.
inline std::string fixture_run_csv(std::size_t samples, double rate_hz) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> freq_noise(0.0, 2e-4), rate_noise(0.0, 5.0 * std::sqrt(rate_hz));
  std::string out = "time_s,case_temp_c,freq_hz,rate_dph,resonator_temp_c,true_bias_dph\n";
  out.reserve(samples * 80);
  const double pi = 3.14159265358979323846;
  double case_c = 25.0;
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const double ambient = 25.0 + 3.0 * std::sin(2 * pi * t / 14400.0);
    const double resonator = ambient + 0.8 * (1.0 - std::exp(-t / 1800.0));
    case_c += (1.0 / rate_hz) / 300.0 * (ambient - case_c);
    append(out, t), out += ',', append(out, case_c), out += ',';
    append(out, fixture_f0_hz + fixture_k_hz_per_c * resonator + freq_noise(rng)), out += ',';
    append(out, fixture_bias_dph(resonator) + rate_noise(rng)), out += ',';
    append(out, resonator), out += ',', append(out, fixture_bias_dph(resonator)), out += '\n';
  }
  return out;
}

inline std::string fixture_model_json() {
  return R"({"format": "resotherm-model", "version": 1,
 "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47},
 "bias": {"coefficients": [1469.5, -36.92, -0.25]},
 "range": {"freq_min_hz": 3836.93, "freq_max_hz": 3840.15}})";
}

struct FixtureFiles {
  std::filesystem::path chamber, run, model;
};

inline FixtureFiles write_fixture(const std::filesystem::path& dir, std::size_t run_samples = 21600,
                                  double rate_hz = 1.0) {
  FixtureFiles f{dir / "chamber.csv", dir / "run.csv", dir / "model.json"};
  write_file(f.chamber, fixture_chamber_csv());
  write_file(f.run, fixture_run_csv(run_samples, rate_hz));
  write_file(f.model, fixture_model_json());
  return f;
}

}  // namespace resotherm::test
