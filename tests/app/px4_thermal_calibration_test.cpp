// PX4 thermal calibration end to end, on warm-up ULogs from a generator of
// this test's own (not src/sim/): a three-axis die-sensor MEMS gyro whose
// bias is a quartic in the die temperature plus a term in its rate of
// change, logged as PX4's sensor_gyro (rad/s, °C, µs). resotherm calibrates
// one warm-up, compensates a second, and exports TC_G params; those params,
// applied with PX4's own formula, are scored against the method of PX4's
// Tools/process_sensor_caldata.py re-implemented here (median filter of 31
// samples, 2 000-bin resampling, a cubic about the mid temperature).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

#include "resotherm/io/output_file.hpp"
#include "resotherm/io/ulog_writer.hpp"
#include "support/cli.hpp"
#include "support/gyro_generator.hpp"

namespace {

using resotherm::test::q;
using resotherm::test::read_file;
using resotherm::test::run_resotherm;
using resotherm::test::scratch_dir;

constexpr double rate_hz = 50.0;
constexpr std::uint32_t device_id = 2293768;

// A warm-up: the die goes from t0_c towards t1_c with time constant tau_s.
struct WarmUp {
  double t0_c, t1_c, tau_s, duration_s;
  unsigned seed;
};

// Per axis: the bias (rad/s) at die temperature T (°C) changing at
// Tdot (°C/min): a quartic about 40 °C and d·Tdot.
struct AxisTruth {
  double c[5];
  double d_per_c_per_min;
  double bias(double t_c, double tdot_c_per_min) const {
    const double u = t_c - 40.0;
    return c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * c[4]))) + d_per_c_per_min * tdot_c_per_min;
  }
};

// d is small: one warm-up cannot tell d·Tdot from a function of T (Tdot
// falls as T rises), so neither method can remove what it does on a
// warm-up of another rate beyond its share that follows T.
const AxisTruth axes[3] = {{{0.010, 2.0e-4, -4.0e-6, 1.5e-7, 6.0e-9}, 2.0e-5},
                           {{-0.004, -1.2e-4, 5.0e-6, -1.0e-7, -5.0e-9}, -1.5e-5},
                           {{0.002, 0.6e-4, 2.0e-6, 0.8e-7, 4.0e-9}, 1.0e-5}};
constexpr double noise_rad_s = 2.0e-3;  // white, per sample

struct Log {
  std::vector<double> time_s, temp_c;
  std::vector<double> rate[3], noise[3];  // measured rate; its noise alone (the floor)
};

Log generate(const WarmUp& w) {
  Log log;
  std::mt19937_64 rng(w.seed);
  std::normal_distribution<double> white(0.0, noise_rad_s), temp_noise(0.0, 0.02);
  const auto n = static_cast<std::size_t>(w.duration_s * rate_hz);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const double temp = w.t1_c - (w.t1_c - w.t0_c) * std::exp(-t / w.tau_s);
    const double tdot = 60.0 * (w.t1_c - temp) / w.tau_s;
    log.time_s.push_back(t);
    log.temp_c.push_back(temp + temp_noise(rng));
    for (int a = 0; a < 3; ++a) {
      log.noise[a].push_back(white(rng));
      log.rate[a].push_back(axes[a].bias(temp, tdot) + log.noise[a].back());
    }
  }
  return log;
}

void write_ulog(const Log& log, const std::string& path) {
  using resotherm::io::UlogType;
  resotherm::io::UlogWriter w(0);
  w.info("ver_hw", "TEST_WARMUP");
  const auto gyro = w.add_topic("sensor_gyro", {{UlogType::uint64, "timestamp"}, {UlogType::uint32, "device_id"},
                                                {UlogType::float32, "x"}, {UlogType::float32, "y"},
                                                {UlogType::float32, "z"}, {UlogType::float32, "temperature"}});
  for (std::size_t i = 0; i < log.time_s.size(); ++i) {
    const double row[] = {std::round(log.time_s[i] * 1e6), double(device_id), log.rate[0][i], log.rate[1][i],
                          log.rate[2][i], log.temp_c[i]};
    w.data(gyro, row);
  }
  resotherm::io::OutputFile out(path);
  out.write(w.bytes());
  out.commit();
}

double stability_10s(const std::vector<double>& y) { return resotherm::test::stability(y, rate_hz, 10.0); }

// PX4's TemperatureCompensation offset for one axis: X0 + X1·dT + X2·dT² + X3·dT³,
// dT = clamp(T, TMIN, TMAX) − TREF, in float as PX4 runs it.
struct Px4Axis {
  float x[4];
};
struct Px4Params {
  float tref, tmin, tmax;
  Px4Axis axis[3];
  std::vector<double> corrected(const Log& log, int a) const {
    std::vector<double> out;
    for (std::size_t i = 0; i < log.time_s.size(); ++i) {
      const float dt = std::clamp(static_cast<float>(log.temp_c[i]), tmin, tmax) - tref;
      const Px4Axis& p = axis[a];
      const float offset = p.x[0] + p.x[1] * dt + p.x[2] * dt * dt + p.x[3] * dt * dt * dt;
      out.push_back(static_cast<double>(static_cast<float>(log.rate[a][i]) - offset));
    }
    return out;
  }
};

Px4Params read_params(const std::string& text) {
  std::map<std::string, double> v;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string s; std::getline(ls, s, '\t');) f.push_back(s);
    if (f.size() == 5) v[f[2]] = std::strtod(f[3].c_str(), nullptr);
  }
  Px4Params p{};
  p.tref = static_cast<float>(v.at("TC_G0_TREF"));
  p.tmin = static_cast<float>(v.at("TC_G0_TMIN"));
  p.tmax = static_cast<float>(v.at("TC_G0_TMAX"));
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k < 4; ++k)
      p.axis[a].x[k] = static_cast<float>(v.at("TC_G0_X" + std::to_string(k) + "_" + std::to_string(a)));
  EXPECT_EQ(v.at("TC_G0_ID"), static_cast<double>(device_id));
  return p;
}

std::vector<double> median_filter_31(const std::vector<double>& y) {
  // scipy.signal.medfilt(y, 31): zero-padded at the ends, as the script gets it.
  std::vector<double> out(y.size()), w;
  for (std::size_t i = 0; i < y.size(); ++i) {
    w.clear();
    for (long j = static_cast<long>(i) - 15; j <= static_cast<long>(i) + 15; ++j)
      w.push_back(j < 0 || j >= static_cast<long>(y.size()) ? 0.0 : y[static_cast<std::size_t>(j)]);
    std::nth_element(w.begin(), w.begin() + 15, w.end());
    out[i] = w[15];
  }
  return out;
}

// Least-squares cubic of y against x (x centred already): normal equations
// in long double, as np.polyfit's small problem is well conditioned here.
std::array<double, 4> cubic_fit(const std::vector<double>& x, const std::vector<double>& y) {
  long double a[4][5] = {};
  for (std::size_t i = 0; i < x.size(); ++i) {
    long double p[4] = {1.0L, x[i], static_cast<long double>(x[i]) * x[i], static_cast<long double>(x[i]) * x[i] * x[i]};
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) a[r][c] += p[r] * p[c];
      a[r][4] += p[r] * y[i];
    }
  }
  for (int c = 0; c < 4; ++c)
    for (int r = c + 1; r < 4; ++r) {
      const long double f = a[r][c] / a[c][c];
      for (int k = c; k < 5; ++k) a[r][k] -= f * a[c][k];
    }
  std::array<double, 4> x_out{};
  for (int r = 3; r >= 0; --r) {
    long double s = a[r][4];
    for (int c = r + 1; c < 4; ++c) s -= a[r][c] * x_out[static_cast<std::size_t>(c)];
    x_out[static_cast<std::size_t>(r)] = static_cast<double>(s / a[r][r]);
  }
  return x_out;
}

// process_sensor_caldata.py's gyro method: median filter, TMIN/TMAX the
// log's extremes, TREF their middle, 2 000 resampled points, a cubic in T − TREF.
Px4Params script_params(const Log& log) {
  const std::vector<double> temp = median_filter_31(log.temp_c);
  Px4Params p{};
  const auto [lo, hi] = std::minmax_element(temp.begin() + 15, temp.end() - 15);
  p.tmin = static_cast<float>(*lo);
  p.tmax = static_cast<float>(*hi);
  p.tref = static_cast<float>(0.5 * (*lo + *hi));
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> rate = median_filter_31(log.rate[a]);
    std::vector<double> x, y;
    const std::size_t n = rate.size() - 30, bins = 2000;
    for (std::size_t b = 0; b < bins; ++b) {
      const std::size_t i0 = 15 + b * n / bins, i1 = 15 + (b + 1) * n / bins;
      double st = 0.0, sr = 0.0;
      for (std::size_t i = i0; i < i1; ++i) {
        st += temp[i];
        sr += rate[i];
      }
      x.push_back(st / static_cast<double>(i1 - i0) - p.tref);
      y.push_back(sr / static_cast<double>(i1 - i0));
    }
    const auto c = cubic_fit(x, y);
    for (int k = 0; k < 4; ++k) p.axis[a].x[k] = static_cast<float>(c[static_cast<std::size_t>(k)]);
  }
  return p;
}

std::vector<double> column_of(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream hs(line);
    for (std::string s; std::getline(hs, s, ',');) header.push_back(s);
  }
  const auto at = static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  EXPECT_LT(at, header.size()) << name << " in " << line;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string s;
    for (std::size_t k = 0; k <= at && std::getline(ls, s, ','); ++k) {
    }
    out.push_back(std::strtod(s.c_str(), nullptr));
  }
  return out;
}

TEST(Px4ThermalCalibration, WarmUpUlogToTcParamsAgainstPx4sMethod) {
  const auto dir = scratch_dir();
  const Log train = generate({12.0, 62.0, 900.0, 3600.0, 11}), check = generate({18.0, 58.0, 600.0, 3000.0, 12});
  write_ulog(train, (dir / "warmup1.ulg").string());
  write_ulog(check, (dir / "warmup2.ulg").string());
  auto r = run_resotherm("calibrate --input " + q(dir / "warmup1.ulg") +
                         " --topic sensor_gyro --sensor-col temperature --rate-col x,y,z --out " + q(dir / "model.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " + q(dir / "warmup2.ulg") +
                    " --topic sensor_gyro --out " + q(dir / "comp.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_resotherm("export --model " + q(dir / "model.json") + " --format px4-params --out " + q(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  const Px4Params ours = read_params(read_file(dir / "resotherm_model.params"));
  const Px4Params script = script_params(train);
  const std::string comp = read_file(dir / "comp.csv");
  for (int a = 0; a < 3; ++a) {
    const std::string name = std::string(1, "xyz"[a]);
    const double floor = stability_10s(check.noise[a]);
    const double resotherm = stability_10s(column_of(comp, name + "_comp"));
    const double px4_ours = stability_10s(ours.corrected(check, a)), px4_script = stability_10s(script.corrected(check, a));
    std::printf("[measured] axis %s: floor %.3g rad/s; resotherm compensate %.3g (%.2fx); TC_G params by PX4's formula: "
                "resotherm %.3g (%.2fx), process_sensor_caldata method %.3g (%.2fx)\n",
                name.c_str(), floor, resotherm, resotherm / floor, px4_ours, px4_ours / floor, px4_script,
                px4_script / floor);
    EXPECT_LE(resotherm, 1.3 * floor) << name;
    EXPECT_LE(px4_ours, 1.05 * px4_script) << name;
  }
}

}  // namespace
