#pragma once
// A small seeded gyro generator for the calib tests, with known truth:
//   chamber setpoint profile → resonator temperature (first-order lag τ)
//   → f(T) = f0 + k·T + k2·T² (+ white frequency noise)
//   → rate = q(T_resonator) + white rate noise (the gyro at rest).
// Deliberately independent of the sim module: the tests score calibrate and
// compensate against this truth, not against another part of the project.
#include <cmath>
#include <cstddef>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "resotherm/io/number_text.hpp"
#include "support/cli.hpp"

namespace resotherm::test {

struct GyroTruth {
  double k_hz_per_c = 0.0536;  // seed paper eq. (18)
  double f0_hz = 3837.47;
  double k2_hz_per_c2 = 0.0;   // small second-order term of f(T)
  std::vector<double> bias_coefficients = {1469.5, -36.92, -0.25};  // eq. (19), °/h, in resonator T
  double lag_tau_s = 0.0;      // resonator lags the chamber (0: follows it)
  double rate_noise = 20.0;    // white, 1σ per sample, rate unit
  double freq_noise_hz = 2e-4; // white, 1σ per sample
  double chamber_noise_c = 0.02;

  double freq_hz(double temp_c) const { return f0_hz + k_hz_per_c * temp_c + k2_hz_per_c2 * temp_c * temp_c; }
  double bias(double temp_c) const {
    double q = 0.0;
    for (std::size_t i = bias_coefficients.size(); i-- > 0;) q = q * temp_c + bias_coefficients[i];
    return q;
  }
};

struct GyroLog {
  std::vector<double> time_s, chamber_temp_c, freq_hz, rate, resonator_temp_c, true_bias;
  std::size_t size() const { return time_s.size(); }
};

// Chamber temperature as a function of time, °C.
using ChamberProfile = std::function<double(double)>;

struct Staircase {
  std::vector<double> setpoints_c;
  double soak_s = 5400.0;           // the paper soaks 1.5 h
  double ramp_c_per_min = 1.0;
  double duration_s() const {
    double d = soak_s * static_cast<double>(setpoints_c.size());
    for (std::size_t i = 1; i < setpoints_c.size(); ++i)
      d += std::abs(setpoints_c[i] - setpoints_c[i - 1]) / ramp_c_per_min * 60.0;
    return d;
  }
  double operator()(double t_s) const {
    for (std::size_t i = 0; i < setpoints_c.size(); ++i) {
      if (t_s < soak_s) return setpoints_c[i];
      t_s -= soak_s;
      if (i + 1 == setpoints_c.size()) return setpoints_c[i];
      const double ramp_s = std::abs(setpoints_c[i + 1] - setpoints_c[i]) / ramp_c_per_min * 60.0;
      if (t_s < ramp_s) return setpoints_c[i] + (setpoints_c[i + 1] - setpoints_c[i]) * t_s / ramp_s;
      t_s -= ramp_s;
    }
    return setpoints_c.back();
  }
};

// The paper's chamber points: −10 … 50 °C every 10 °C.
inline Staircase paper_staircase(double soak_s = 5400.0) {
  return Staircase{{-10, 0, 10, 20, 30, 40, 50}, soak_s, 1.0};
}

inline GyroLog simulate_gyro(const GyroTruth& g, const ChamberProfile& chamber, double duration_s,
                             double sample_rate_hz, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  GyroLog log;
  const double dt = 1.0 / sample_rate_hz;
  const auto n = static_cast<std::size_t>(duration_s * sample_rate_hz);
  const double alpha = g.lag_tau_s > 0 ? 1.0 - std::exp(-dt / g.lag_tau_s) : 1.0;
  double resonator = chamber(0.0);  // soaked at the start
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    const double tc = chamber(t);
    resonator += alpha * (tc - resonator);
    log.time_s.push_back(t);
    log.chamber_temp_c.push_back(tc + g.chamber_noise_c * normal(rng));
    log.freq_hz.push_back(g.freq_hz(resonator) + g.freq_noise_hz * normal(rng));
    const double q = g.bias(resonator);
    log.rate.push_back(q + g.rate_noise * normal(rng));
    log.resonator_temp_c.push_back(resonator);
    log.true_bias.push_back(q);
  }
  return log;
}

struct ColumnNames {
  std::string time = "time_s", temp = "chamber_temp_c", freq = "freq_hz", rate = "rate_dph";
};

// The log as CSV text (shortest round-trip numbers), truth columns last.
inline std::string gyro_csv(const GyroLog& log, const ColumnNames& c = {}) {
  std::string s = c.time + "," + c.temp + "," + c.freq + "," + c.rate + ",resonator_temp_c,true_bias\n";
  for (std::size_t i = 0; i < log.size(); ++i) {
    for (double v : {log.time_s[i], log.chamber_temp_c[i], log.freq_hz[i], log.rate[i], log.resonator_temp_c[i]}) {
      io::append_number(s, v);
      s += ',';
    }
    io::append_number(s, log.true_bias[i]);
    s += '\n';
  }
  return s;
}

inline void write_gyro_csv(const std::filesystem::path& path, const GyroLog& log, const ColumnNames& c = {}) {
  write_file(path, gyro_csv(log, c));
}

// Bias stability: 1σ (n − 1) of non-overlapping τ-averages (GJB 2426A style).
inline double stability(const std::vector<double>& x, double sample_rate_hz, double tau_s = 10.0) {
  const auto m = static_cast<std::size_t>(std::lround(tau_s * sample_rate_hz));
  std::vector<double> means;
  for (std::size_t i = 0; i + m <= x.size(); i += m) {
    double s = 0.0;
    for (std::size_t j = i; j < i + m; ++j) s += x[j];
    means.push_back(s / static_cast<double>(m));
  }
  double mean = 0.0;
  for (double v : means) mean += v;
  mean /= static_cast<double>(means.size());
  double ss = 0.0;
  for (double v : means) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(means.size() - 1));
}

}  // namespace resotherm::test
