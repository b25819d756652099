// `resotherm noise`: noise parameters for navigation filters. A simulated
// three-axis record with known N and K (3 h at 100 Hz) scored in every
// output format, each file read back by a parser; the MPU-6050 log against a
// plain numpy overlapping Allan deviation; constant, quantised and short
// axes; the usage errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

constexpr double deg = 180.0 / std::numbers::pi;
// The truth, rad/s/√Hz and rad/s²/√Hz; the columns are in °/s.
constexpr double n_true = 1e-4, k_true = 1e-5;

// Columns gx_dps, gy_dps, gz_dps of white noise N plus rate random walk K
// (per axis its own seed), rate_hz samples a second, no time column.
std::string three_axis_csv(const std::filesystem::path& path, std::size_t n, double rate_hz, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double dt = 1 / rate_hz;
  double walk[3] = {0, 0, 0};
  std::string text = "gx_dps,gy_dps,gz_dps\n";
  text.reserve(n * 48);
  char buf[96];
  for (std::size_t i = 0; i < n; ++i) {
    double v[3];
    for (int a = 0; a < 3; ++a) {
      walk[a] += k_true * std::sqrt(dt) * g(rng);
      v[a] = (n_true / std::sqrt(dt) * g(rng) + walk[a]) * deg;
    }
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g\n", v[0], v[1], v[2]);
    text += buf;
  }
  // Written aside and renamed into place: ctest runs each test in its own
  // process, in parallel, and another may be reading the same record.
  const std::filesystem::path aside = path.string() + "." + std::to_string(::getpid()) + ".tmp";
  write_file(aside, text);
  std::filesystem::rename(aside, path);
  return path.string();
}

// The 3 h record, written once for the tests that score it.
const std::string& simulated_record() {
  static const std::string path = [] {
    const auto dir = std::filesystem::path(RESOTHERM_TEST_TMP) / "NoiseCli.record";
    std::filesystem::create_directories(dir);
    return three_axis_csv(dir / "three_axis_3h.csv", 3 * 3600 * 100, 100.0, 2024);
  }();
  return path;
}

// key: value lines of a YAML file (nesting flattened, comments and
// directives skipped); enough for the flat files written here.
std::map<std::string, std::string> yaml_keys(const std::string& text) {
  std::map<std::string, std::string> keys;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] == '#' || line[first] == '%' || line.compare(first, 3, "---") == 0)
      continue;
    const auto colon = line.find(':', first);
    EXPECT_NE(colon, std::string::npos) << "not a key: value line: " << line;
    if (colon == std::string::npos) continue;
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    const auto hash = value.find(" #");
    if (hash != std::string::npos) value.erase(hash);
    keys[line.substr(first, colon - first)] = value;
  }
  return keys;
}

double number(const std::map<std::string, std::string>& keys, const std::string& key) {
  const auto it = keys.find(key);
  EXPECT_NE(it, keys.end()) << key;
  return it == keys.end() ? NAN : std::stod(it->second);
}

// Parameter files: PX4's tab-separated QGroundControl lines (vehicle,
// component, name, value, type) and ArduPilot's NAME,VALUE lines.
std::map<std::string, double> parameter_lines(const std::string& text, char sep, std::size_t name_field) {
  std::map<std::string, double> params;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, sep)) f.push_back(cell);
    EXPECT_GT(f.size(), name_field + 1) << line;
    if (f.size() > name_field + 1) params[f[name_field]] = std::stod(f[name_field + 1]);
  }
  return params;
}

TEST(NoiseCli, SimulatedThreeAxesGiveTheTruthWithCoveringIntervals) {
  const auto r = run_resotherm("noise --input " + simulated_record() + " --col gx_dps,gy_dps,gz_dps --rate-hz 100 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["axes"].size(), 3u);
  for (const auto& axis : j["axes"]) {
    SCOPED_TRACE(axis["column"].get<std::string>());
    EXPECT_EQ(axis["kind"], "noise");
    const auto& n = axis["terms"]["angle_random_walk"];
    const auto& k = axis["terms"]["rate_random_walk"];
    ASSERT_TRUE(n["shows"].get<bool>());
    ASSERT_TRUE(k["shows"].get<bool>());
    EXPECT_EQ(n["si"]["unit"], "rad/s/sqrt(Hz)");
    EXPECT_EQ(k["si"]["unit"], "rad/s^2/sqrt(Hz)");
    EXPECT_NEAR(n["si"]["value"].get<double>() / n_true, 1.0, 0.03);
    EXPECT_NEAR(k["si"]["value"].get<double>() / k_true, 1.0, 0.25);
    EXPECT_LE(n["si"]["low"].get<double>(), n_true);
    EXPECT_GE(n["si"]["high"].get<double>(), n_true);
    EXPECT_LE(k["si"]["low"].get<double>(), k_true);
    EXPECT_GE(k["si"]["high"].get<double>(), k_true);
    // The column's unit and the customary ones are the same figure.
    EXPECT_NEAR(n["value"].get<double>() / deg / n["si"]["value"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(n["customary"]["value"].get<double>() / (n["si"]["value"].get<double>() * deg * 60), 1.0, 1e-12);
    EXPECT_EQ(n["customary"]["unit"], "deg/sqrt(h)");
    EXPECT_GT(axis["sigma_min"].get<double>(), 0.0);
    EXPECT_EQ(axis["model_deviation"].size(), axis["tau_s"].size());
    // The Welch spectrum's white level is the same N (°/s/√Hz here).
    const auto& psd = axis["psd"];
    EXPECT_EQ(psd["segment"], 4096);
    EXPECT_EQ(psd["frequency_hz"].size(), 2049u);
    EXPECT_EQ(psd["psd"].size(), 2049u);
    EXPECT_NEAR(psd["white_density"].get<double>() / deg / n_true, 1.0, 0.03);
  }
}

TEST(NoiseCli, EveryFilterFormatReadsBackToTheTruth) {
  const std::string base = "noise --input " + simulated_record() + " --col gx_dps,gy_dps,gz_dps --rate-hz 100 --format ";
  const auto kalibr = run_resotherm(base + "kalibr");
  ASSERT_EQ(kalibr.status, 0) << kalibr.err;
  const auto kk = yaml_keys(kalibr.out);
  const double nd = number(kk, "gyroscope_noise_density"), rw = number(kk, "gyroscope_random_walk");
  EXPECT_NEAR(nd / n_true, 1.0, 0.03);
  EXPECT_NEAR(rw / k_true, 1.0, 0.25);
  EXPECT_EQ(number(kk, "update_rate"), 100.0);
  EXPECT_NE(kalibr.out.find("sqrt(update_rate)"), std::string::npos);  // the conversion is written out

  const auto ov = yaml_keys(run_resotherm(base + "openvins").out);
  EXPECT_EQ(number(ov, "gyroscope_noise_density"), nd);
  EXPECT_EQ(number(ov, "gyroscope_random_walk"), rw);
  EXPECT_EQ(number(ov, "update_rate"), 100.0);
  const auto vins = yaml_keys(run_resotherm(base + "vins").out);
  EXPECT_EQ(number(vins, "gyr_n"), nd);
  EXPECT_EQ(number(vins, "gyr_w"), rw);
  const auto orb = yaml_keys(run_resotherm(base + "orbslam3").out);
  EXPECT_EQ(number(orb, "IMU.NoiseGyro"), nd);
  EXPECT_EQ(number(orb, "IMU.GyroWalk"), rw);
  EXPECT_EQ(number(orb, "IMU.Frequency"), 100.0);
  // The autopilots take per-step σ over their prediction step: N/√dt, K/√dt.
  const auto px4 = run_resotherm(base + "px4");
  ASSERT_EQ(px4.status, 0) << px4.err;
  const auto p = parameter_lines(px4.out, '\t', 2);
  EXPECT_NEAR(p.at("EKF2_GYR_NOISE") / (nd / std::sqrt(0.010)), 1.0, 1e-6);
  EXPECT_NEAR(p.at("EKF2_GYR_B_NOISE") / (rw / std::sqrt(0.010)), 1.0, 1e-6);
  const auto ap = run_resotherm(base + "ardupilot");
  ASSERT_EQ(ap.status, 0) << ap.err;
  const auto a = parameter_lines(ap.out, ',', 0);
  EXPECT_NEAR(a.at("EK3_GYRO_P_NSE") / (nd / std::sqrt(0.012)), 1.0, 1e-6);
  EXPECT_NEAR(a.at("EK3_GBIAS_P_NSE") / (rw / std::sqrt(0.012)), 1.0, 1e-6);
  EXPECT_EQ(a.size(), 2u);
}

TEST(NoiseCli, TextTableAndAtomicOut) {
  const auto dir = scratch_dir();
  const auto csv = three_axis_csv(dir / "short.csv", 60000, 100.0, 7);
  const auto out = dir / "imu.yaml";
  const auto r = run_resotherm("noise --input " + q(csv) + " --col gx_dps,gy_dps,gz_dps --rate-hz 100 --format kalibr --out " + q(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const auto keys = yaml_keys(read_file(out));
  EXPECT_GT(number(keys, "gyroscope_noise_density"), 0.0);
  // Only the file: no temporary left beside it.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);
  const auto t = run_resotherm("noise --input " + q(csv) + " --col gx_dps,gy_dps,gz_dps --rate-hz 100");
  ASSERT_EQ(t.status, 0) << t.err;
  for (const char* s : {"column 'gx_dps'", "column 'gz_dps'", "N angle_random_walk", "rad/s/sqrt(Hz)", "deg/sqrt(h)",
                        "sigma_min", "tau_min", "95 % intervals", "slope line", "PSD (Welch"})
    EXPECT_NE(t.out.find(s), std::string::npos) << s;
  // The output never replaces the input.
  const auto same = run_resotherm("noise --input " + q(csv) + " --col gx_dps --rate-hz 100 --out " + q(csv));
  EXPECT_EQ(same.status, 1);
}

TEST(NoiseCli, FigureHasEachAxisAndItsModel) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not found: no figure to draw";
  const auto dir = scratch_dir();
  const auto csv = three_axis_csv(dir / "rec.csv", 30000, 100.0, 5);
  const auto r = run_resotherm("noise --input " + q(csv) + " --col gx_dps,gy_dps,gz_dps --rate-hz 100 --figure " +
                               q(dir / "fig"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = read_file(dir / "fig" / "adev.svg");
  for (const char* s : {"gx_dps model", "gy_dps model", "gz_dps model", "gz_dps, 68 % confidence", "(dps)"})
    EXPECT_NE(svg.find(s), std::string::npos) << s;
}

// The numbers of column `col` of a figure's data file (after its "# ..." header).
std::vector<double> dat_column(const std::filesystem::path& path, std::size_t col) {
  std::istringstream in(read_file(path));
  std::vector<double> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double v = 0;
    for (std::size_t c = 0; c <= col; ++c) row >> v;
    out.push_back(v);
  }
  return out;
}

TEST(NoiseCli, SpectrumFigureHasEachAxisAndItsWhiteLevel) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not found: no figure to draw";
  const auto dir = scratch_dir();
  const auto csv = three_axis_csv(dir / "rec.csv", 30000, 100.0, 5);
  const std::string base = "noise --input " + q(csv) + " --col gx_dps,gy_dps,gz_dps --rate-hz 100 ";
  const auto r = run_resotherm(base + "--figure " + q(dir / "fig"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = read_file(dir / "fig" / "psd.svg");
  const auto j = nlohmann::json::parse(run_resotherm(base + "--format json").out);
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string column = j["axes"][a]["column"];
    const double n = j["axes"][a]["terms"]["angle_random_walk"]["value"].get<double>();
    // The key names the curve and the level with the Allan fit's N (gnuplot's enhanced text keeps the _).
    char level[96];
    std::snprintf(level, sizeof level, "%s N = %.4g dps/√Hz (Allan fit)", column.c_str(), n);
    EXPECT_NE(svg.find(">" + column + "</tspan>"), std::string::npos) << column;
    EXPECT_NE(svg.find(level), std::string::npos) << level;
    const auto stem = dir / "fig" / ("psd_curve" + std::to_string(a + 1));
    const auto f = dat_column(stem.string() + ".dat", 0), d = dat_column(stem.string() + ".dat", 1);
    ASSERT_EQ(f.size(), j["axes"][a]["psd"]["frequency_hz"].size() - 1);  // the 0 Hz bin left out of the log axis
    EXPECT_GT(f.front(), 0.0);
    EXPECT_DOUBLE_EQ(f.back(), 50.0);
    // The level is N, and white noise's density √(S/2) sits on it: the mean above 2.5 Hz within 5 %.
    const auto lv = dat_column(stem.string() + "_level.dat", 1);
    ASSERT_EQ(lv.size(), 2u);
    EXPECT_DOUBLE_EQ(lv[0], n);
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f[i] > 2.5) sum += d[i] * d[i], ++count;
    EXPECT_NEAR(std::sqrt(sum / count) / n, 1.0, 0.05);
  }
  EXPECT_NE(svg.find("Noise spectrum (Welch)"), std::string::npos);
  EXPECT_NE(svg.find("(dps/√Hz)"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "fig" / "adev.svg"));
}

TEST(NoiseCli, ConstantAndQuantisedAxesAreReportedAsSuch) {
  const auto dir = scratch_dir();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "time_s,gx_dps,gy_dps,gz_dps\n";
  char buf[96];
  for (int i = 0; i < 20000; ++i) {
    const int level = g(rng) > 0 ? 1 : 0;  // a readout stepping between two counts
    std::snprintf(buf, sizeof buf, "%.2f,0.25,%.3f,%.9g\n", i * 0.01, level * 0.061, 0.05 * g(rng));
    text += buf;
  }
  write_file(dir / "axes.csv", text);
  const auto r = run_resotherm("noise --input " + q(dir / "axes.csv") + " --col gx_dps,gy_dps,gz_dps --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["axes"][0]["kind"], "constant");
  EXPECT_EQ(j["axes"][0]["constant_value"], 0.25);
  EXPECT_EQ(j["axes"][1]["kind"], "quantization_only");
  EXPECT_EQ(j["axes"][1]["distinct_values"], 2);
  EXPECT_EQ(j["axes"][2]["kind"], "noise");
  EXPECT_EQ(j["axes"][0]["tau0_from"], "time column 'time_s'");
  const auto t = run_resotherm("noise --input " + q(dir / "axes.csv") + " --col gx_dps,gy_dps,gz_dps");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("constant: every sample is 0.25"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("quantisation only: the samples take 2 values"), std::string::npos) << t.out;
}

TEST(NoiseCli, ShortRecordsSayWhichTermNeedsALongerRecord) {
  const auto dir = scratch_dir();
  // 131 s of white noise: no rate random walk to see; the warning says how long a record it needs.
  const auto csv = three_axis_csv(dir / "short.csv", 13100, 100.0, 11);
  const auto r = run_resotherm("noise --input " + q(csv) + " --col gx_dps --rate-hz 100 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool k_warning = false;
  for (const auto& w : j["axes"][0]["warnings"]) {
    const std::string s = w.get<std::string>();
    if (s.rfind("K (rate random walk) does not show", 0) == 0 && s.find("record longer than") != std::string::npos)
      k_warning = true;
  }
  EXPECT_TRUE(k_warning) << j["axes"][0]["warnings"].dump();
  // Too few samples for three τ points: a data error naming the column.
  write_file(dir / "tiny.csv", "gx_dps\n1\n2\n3\n4\n5\n");
  const auto tiny = run_resotherm("noise --input " + q(dir / "tiny.csv") + " --col gx_dps --rate-hz 100");
  EXPECT_EQ(tiny.status, 1);
  EXPECT_NE(tiny.err.find("'gx_dps'"), std::string::npos) << tiny.err;
}

TEST(NoiseCli, UsageErrors) {
  const auto dir = scratch_dir();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "gyro_x,gyro_y\n";
  for (int i = 0; i < 2000; ++i) text += std::to_string(g(rng)) + "," + std::to_string(g(rng)) + "\n";
  write_file(dir / "raw.csv", text);
  // A filter file needs SI: an unknown unit is bad usage, naming the column.
  const auto r = run_resotherm("noise --input " + q(dir / "raw.csv") + " --col gyro_x --rate-hz 10 --format px4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'gyro_x'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--unit"), std::string::npos) << r.err;
  EXPECT_EQ(run_resotherm("noise --input " + q(dir / "raw.csv") + " --col gyro_x,gyro_x --rate-hz 10").status, 2);
  EXPECT_EQ(run_resotherm("noise --input " + q(dir / "raw.csv") + " --col gyro_x --rate-hz 10 --format yaml").status, 2);
  const auto ok = run_resotherm("noise --input " + q(dir / "raw.csv") + " --col gyro_x,gyro_y --unit dps --rate-hz 10 --format px4");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// A python3 with numpy: the one on PATH, else Debian's.
std::string python_with_numpy() {
  for (const char* py : {"python3", "/usr/bin/python3"})
    if (std::system((std::string(py) + " -c 'import numpy' >/dev/null 2>&1").c_str()) == 0) return py;
  return "";
}

TEST(NoiseCli, Mpu6050TableAndDeviationAgainstNumpy) {
  const std::string log = shared_data("real/mpu6050/mpu6050_static10min.csv");
  if (!std::filesystem::exists(log)) GTEST_SKIP() << "no " << log;
  // The host clock's jitter fails the time column's 1 % check: the mean rate
  // over the log, (rows − 1)/(t_last − t_first) = 65066/655.13366 s.
  const std::string rate = "99.3171378188689";
  const auto t = run_resotherm("noise --input " + q(log) + " --col gx_dps,gy_dps,gz_dps --rate-hz " + rate);
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("column 'gy_dps'"), std::string::npos);
  const auto r = run_resotherm("noise --input " + q(log) + " --col gx_dps,gy_dps,gz_dps --rate-hz " + rate + " --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& axis : j["axes"]) {
    // An MPU-6050 gyro: N of the order of 0.005–0.05 °/s/√Hz (datasheet: 0.005 °/s/√Hz rate noise density).
    const double n = axis["terms"]["angle_random_walk"]["value"].get<double>();
    EXPECT_GT(n, 0.003);
    EXPECT_LT(n, 0.05);
  }
  const std::string py = python_with_numpy();
  if (py.empty()) GTEST_SKIP() << "python3 with numpy not found: the numpy comparison is skipped";
  // σ(1 s) from adev (m = 99, the nearest to 1 s) and the octave curve of noise, per axis,
  // against a plain numpy overlapping Allan deviation (SP 1065 eq. (10) over the phase).
  const auto dir = scratch_dir();
  write_file(dir / "oadev.py",
             "import sys, json, numpy as np\n"
             "path, col, rate = sys.argv[1], sys.argv[2], float(sys.argv[3])\n"
             "ms = [int(v) for v in sys.argv[4].split(',')]\n"
             "names = open(path).readline().strip().split(',')\n"
             "y = np.loadtxt(path, delimiter=',', skiprows=1, usecols=[names.index(col)])\n"
             "tau0 = 1.0 / rate\n"
             "x = np.concatenate(([0.0], np.cumsum(y - y.mean()))) * tau0\n"
             "out = []\n"
             "for m in ms:\n"
             "    d = x[2*m:] - 2*x[m:-m] + x[:-2*m]\n"
             "    out.append(float(np.sqrt(np.sum(d*d) / (2.0 * (m*tau0)**2 * d.size))))\n"
             "print(json.dumps(out))\n");
  for (const auto& axis : j["axes"]) {
    const std::string col = axis["column"];
    SCOPED_TRACE(col);
    const auto a = run_resotherm("adev --input " + q(log) + " --col " + col + " --rate-hz " + rate + " --taus 1 --json");
    ASSERT_EQ(a.status, 0) << a.err;
    const auto aj = nlohmann::json::parse(a.out);
    ASSERT_EQ(aj["m"].size(), 1u);
    std::string ms = std::to_string(aj["m"][0].get<std::size_t>());
    std::vector<double> ours{aj["adev"][0].get<double>()};
    const std::vector<double> taus = axis["tau_s"];
    const std::vector<double> devs = axis["deviation"];
    for (std::size_t i = 0; i < taus.size(); ++i) {
      ms += "," + std::to_string(static_cast<std::size_t>(std::llround(taus[i] * std::stod(rate))));
      ours.push_back(devs[i]);
    }
    const std::string cmd = py + " " + q(dir / "oadev.py") + " " + q(log) + " " + col + " " + rate + " " + ms + " > " +
                            q(dir / (col + ".json"));
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const auto ref = nlohmann::json::parse(read_file(dir / (col + ".json")));
    ASSERT_EQ(ref.size(), ours.size());
    EXPECT_NEAR(aj["tau_s"][0].get<double>(), 1.0, 0.01);
    for (std::size_t i = 0; i < ours.size(); ++i) EXPECT_NEAR(ours[i] / ref[i].get<double>(), 1.0, 1e-9) << i;
  }
}

}  // namespace
}  // namespace resotherm::test
