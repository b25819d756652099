#pragma once
// A second gyro simulator family, written apart from src/sim/ (no shared
// code or structure) to score calibration on gyros it was not tuned on:
//  - thermal paths in parallel, not in series: T_res = w·L(τa) + (1 − w)·L(τb)
//    of the chamber (or a critically damped two-pole: L(τ) twice), each L an
//    exact first-order step over Δt;
//  - a bias polynomial of order 4 in T_res, plus a gradient term on the
//    resonator's own instantaneous dT_res/dt (°/h per °C/min), no filter;
//  - a scale-factor curve of order 3–4 in T_res (ppm);
//  - noise: white rate (ARW), a first-order Gauss–Markov bias wander,
//    white frequency (PLL) noise, quantisation of rate and frequency;
//  - rate-table steps of a few minutes; glitches planted at known rows:
//    full-scale rate words and PLL slips (a few samples of frequency off).
// Columns: time_s, chamber_c, freq_hz, sensor_c (a die sensor reading
// T_res), rate, ref_rate, true_bias (the thermal part: what a perfect model
// removes), true_sf_ppm.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace resotherm::test::independent {

struct Gyro {
  double f0_hz = 41250.0, k_hz_per_c = -1.84;         // a different resonator: negative k
  double tau_a_s = 300, tau_b_s = 2400, weight_a = 0.35;  // parallel paths
  bool critically_damped = false;                      // T_res = L(τa)∘L(τa) instead
  double t_ref_c = 20.0;
  double bias[5] = {35.0, -2.4, 0.045, 6e-4, -1.2e-5};  // °/h per (T − t_ref)ⁱ
  double gradient_dph_per_c_per_min = 0.0;
  double sf_ppm[5] = {0, 0, 0, 0, 0};                  // per (T − t_ref)ʲ
  double arw_dph = 0.6;                                // white rate noise per sample, °/h
  double wander_dph = 0.05, wander_tau_s = 900;        // Gauss–Markov bias wander
  double freq_noise_hz = 2e-4, freq_quantum_hz = 1e-4, rate_quantum = 0.002;
  double sensor_offset_c = 0.8, sensor_noise_c = 0.02;
  double rate_scale = 1.0;                             // 1/3600: the output in °/s
};

struct Glitches {
  std::vector<std::size_t> spike_rows;                 // rate replaced by a full-scale word
  double full_scale = 1.8e6;                           // °/h (500 °/s)
  std::vector<std::size_t> slip_rows;                  // frequency off for slip_samples from each
  std::size_t slip_samples = 4;
  double slip_hz = 0.9;
};

struct Log {
  std::vector<double> time_s, chamber_c, freq_hz, sensor_c, rate, ref_rate, true_bias, true_sf_ppm, true_temp_c;
};

// A small, fixed generator (xorshift + Box–Muller), not std's: the family is
// reproducible on every platform.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 1) {}
  double operator()() {
    if (has_) return has_ = false, spare_;
    double u, v, r;
    do {
      u = 2 * uniform() - 1, v = 2 * uniform() - 1, r = u * u + v * v;
    } while (r >= 1 || r == 0);
    const double m = std::sqrt(-2 * std::log(r) / r);
    spare_ = v * m, has_ = true;
    return u * m;
  }

 private:
  double uniform() {
    s_ ^= s_ << 13, s_ ^= s_ >> 7, s_ ^= s_ << 17;
    return static_cast<double>(s_ >> 11) * 0x1.0p-53;
  }
  std::uint64_t s_;
  double spare_ = 0;
  bool has_ = false;
};

inline double poly(const double* c, int n, double x) {
  double r = 0;
  for (int i = n - 1; i >= 0; --i) r = r * x + c[i];
  return r;
}

// chamber(t) in °C, table(t) the reference rate (°/h × rate_scale), duration and step in s.
inline Log simulate(const Gyro& g, const std::function<double(double)>& chamber, const std::function<double(double)>& table,
                    double duration_s, double dt_s, std::uint64_t seed, const Glitches& glitches = {}) {
  Log log;
  Normal rnd(seed);
  const auto n = static_cast<std::size_t>(duration_s / dt_s) + 1;
  for (auto* v : {&log.time_s, &log.chamber_c, &log.freq_hz, &log.sensor_c, &log.rate, &log.ref_rate, &log.true_bias,
                  &log.true_sf_ppm, &log.true_temp_c})
    v->reserve(n);
  const double c0 = chamber(0.0);
  double la = c0, lb = c0, wander = 0;  // soaked start
  const double ea = std::exp(-dt_s / g.tau_a_s), eb = std::exp(-dt_s / g.tau_b_s), ew = std::exp(-dt_s / g.wander_tau_s);
  double prev_temp = c0;
  std::size_t slip_left = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt_s;
    const double ch = chamber(t);
    if (i > 0) {
      la = ch + (la - ch) * ea;
      lb = g.critically_damped ? la + (lb - la) * ea : ch + (lb - ch) * eb;
    }
    const double temp = g.critically_damped ? lb : g.weight_a * la + (1 - g.weight_a) * lb;
    const double rate_c_per_min = i == 0 ? 0.0 : (temp - prev_temp) / dt_s * 60.0;
    prev_temp = temp;
    const double u = temp - g.t_ref_c;
    const double bias = (poly(g.bias, 5, u) + g.gradient_dph_per_c_per_min * rate_c_per_min) * g.rate_scale;
    const double sf = poly(g.sf_ppm, 5, u);
    const double omega = table(t);
    wander = wander * ew + g.wander_dph * std::sqrt(1 - ew * ew) * rnd();
    double rate = omega * (1 + 1e-6 * sf) + bias + (wander + g.arw_dph * rnd()) * g.rate_scale;
    rate = std::round(rate / g.rate_quantum) * g.rate_quantum;
    double f = g.f0_hz + g.k_hz_per_c * temp + g.freq_noise_hz * rnd();
    f = std::round(f / g.freq_quantum_hz) * g.freq_quantum_hz;
    for (std::size_t r : glitches.slip_rows)
      if (r == i) slip_left = glitches.slip_samples;
    if (slip_left > 0) f += glitches.slip_hz, --slip_left;
    for (std::size_t r : glitches.spike_rows)
      if (r == i) rate = glitches.full_scale * g.rate_scale;
    log.time_s.push_back(t);
    log.chamber_c.push_back(ch);
    log.freq_hz.push_back(f);
    log.sensor_c.push_back(std::round((temp + g.sensor_offset_c + g.sensor_noise_c * rnd()) / 0.01) * 0.01);
    log.rate.push_back(rate);
    log.ref_rate.push_back(omega);
    log.true_bias.push_back(bias);
    log.true_sf_ppm.push_back(sf);
    log.true_temp_c.push_back(temp);
  }
  return log;
}

// Piecewise-linear profile through (t, value) points, held after the last.
inline std::function<double(double)> profile(std::vector<std::pair<double, double>> pts) {
  return [pts](double t) {
    if (t <= pts.front().first) return pts.front().second;
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (t <= pts[i].first)
        return pts[i - 1].second + (pts[i].second - pts[i - 1].second) * (t - pts[i - 1].first) / (pts[i].first - pts[i - 1].first);
    return pts.back().second;
  };
}

}  // namespace resotherm::test::independent
