#pragma once
// Shared by the firmware tests: reference models, a scratch folder, running
// a command, and building and running the exported C with the harness of
// tests/firmware/target/ (prefix rtm).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "resotherm/firmware/c_export.hpp"
#include "resotherm/firmware/float_reexpansion.hpp"
#include "resotherm/firmware/reference_paths.hpp"

namespace fwtest {

using namespace resotherm::firmware;

// Seed paper's gyro (Zheng et al. 2017): k = 0.0535 Hz/°C, f0 = 3837.46 Hz,
// q = 1474.6 − 36.77·T − 0.249·T² °/h over −10 .. 50 °C.
inline ExportModel paper_gyro() {
  ExportModel m;
  m.k_hz_per_c = 0.0535;
  m.f0_hz = 3837.46;
  m.bias_coefficients = {1474.6, -36.77, -0.249};
  m.range_min = m.f0_hz + m.k_hz_per_c * -10.0;
  m.range_max = m.f0_hz + m.k_hz_per_c * 50.0;
  m.provenance = {"seed paper gyro, Zheng et al. 2017"};
  return m;
}

// A 5 kHz resonator whose frequency falls with temperature, cubic bias, −40 .. 85 °C.
inline ExportModel five_khz_negative_k() {
  ExportModel m;
  m.k_hz_per_c = -0.118;
  m.f0_hz = 5002.3;
  m.bias_coefficients = {-310.0, 12.5, 0.081, -0.00093};
  m.range_min = m.f0_hz + m.k_hz_per_c * 85.0;
  m.range_max = m.f0_hz + m.k_hz_per_c * -40.0;
  return m;
}

// A sensor model with every optional term (scale factor, dT/dt), and a
// provenance line that would close a C comment.
inline ExportModel sensor_with_everything() {
  ExportModel m;
  m.kind = ThermometerKind::sensor;
  m.bias_coefficients = {35.0, -2.1, 0.012, 1.5e-4};
  m.scale_factor_ppm = {150.0, -22.0, 0.35};
  m.rate_term = RateTerm{8.5, 40.0};
  m.range_min = -30.0;
  m.range_max = 75.0;
  m.provenance = {"synthetic: sensor, scale factor, dT/dt term", "a comment closer */ in the text"};
  return m;
}

inline std::string scratch(const std::string& name) {
  const char* env = std::getenv("RESOTHERM_TEST_TMP");
  std::filesystem::path dir = std::filesystem::path(env ? env : RESOTHERM_TEST_TMP) / "firmware" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command; stdout into *out; returns the exit status.
inline int run(const std::string& cmd, std::string* out = nullptr) {
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  const int status = pclose(p);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string q(const std::string& s) { return "'" + s + "'"; }

struct Cases {
  std::vector<double> in64;  // f in Hz or T in °C
  std::vector<float> in32;   // f − f_ref in Hz, or T in °C, in float
  std::vector<float> rate;
  double dt_s = 1.0;
};

// n inputs: random over the range widened by `beyond` of its span on each
// side, the two end points first; or (trajectory) a smooth sweep up and down
// the range in time order, for the dT/dt term.
inline Cases make_cases(const ExportModel& m, const FloatProgram& p, std::size_t n, unsigned seed,
                        bool trajectory = false, double beyond = 0.2) {
  std::mt19937_64 rng(seed);
  const double span = m.range_max - m.range_min;
  std::uniform_real_distribution<double> in(m.range_min - beyond * span, m.range_max + beyond * span);
  std::uniform_real_distribution<float> rate(-2000.0f, 2000.0f);
  std::normal_distribution<double> jitter(0.0, 1e-4 * span);
  Cases c;
  for (std::size_t i = 0; i < n; ++i) {
    double x;
    if (trajectory)
      x = m.range_min + span * (0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n))) +
          jitter(rng);
    else
      x = i == 0 ? m.range_min : i == 1 ? m.range_max : in(rng);
    c.in64.push_back(x);
    c.in32.push_back(p.kind == ThermometerKind::sensor ? static_cast<float>(x) : static_cast<float>(x - p.input_ref));
    c.rate.push_back(rate(rng));
  }
  return c;
}

inline std::string hexfloat(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

inline std::string cases_header(const Cases& c) {
  std::string s = "/* written by the firmware tests */\n#define N_CASES " + std::to_string(c.in64.size()) + "\n";
  s += "#define CASE_DT_S " + hexfloat(c.dt_s) + "\n#define CASE_DT_S_F32 " + hexfloat(static_cast<float>(c.dt_s)) + "f\n";
  s += "static const double case_in64[N_CASES] = {\n";
  for (double v : c.in64) s += hexfloat(v) + ",\n";
  s += "};\nstatic const float case_in32[N_CASES] = {\n";
  for (float v : c.in32) s += hexfloat(v) + "f,\n";
  s += "};\nstatic const float case_rate[N_CASES] = {\n";
  for (float v : c.rate) s += hexfloat(v) + "f,\n";
  s += "};\n";
  return s;
}

struct Row {
  float f32 = 0;
  double f64 = 0;
  int in32 = 0, in64 = 0;
  float step32 = 0;
  double step64 = 0;
};

inline float from_bits32(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline double from_bits64(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}

// The harness' output; "done" must close it.
inline std::vector<Row> parse_rows(const std::string& text, bool step) {
  std::vector<Row> rows;
  std::istringstream in(text);
  std::string line;
  bool done = false;
  while (std::getline(in, line)) {
    if (line == "done") {
      done = true;
      break;
    }
    std::istringstream ls(line);
    std::string a, b, s32, s64;
    Row r;
    ls >> a >> b >> r.in32 >> r.in64;
    r.f32 = from_bits32(static_cast<std::uint32_t>(std::stoul(a, nullptr, 16)));
    r.f64 = from_bits64(std::stoull(b, nullptr, 16));
    if (step) {
      ls >> s32 >> s64;
      r.step32 = from_bits32(static_cast<std::uint32_t>(std::stoul(s32, nullptr, 16)));
      r.step64 = from_bits64(std::stoull(s64, nullptr, 16));
    }
    rows.push_back(r);
  }
  if (!done) rows.clear();
  return rows;
}

inline std::string target_dir() { return RESOTHERM_FIRMWARE_TARGET_DIR; }

// The strict flags the exported C must compile under (C99, pedantic, -Werror).
inline const char* strict_c_flags() { return "-std=c99 -pedantic -Wall -Wextra -Werror"; }

// Exports `m` with prefix rtm into dir and writes cases.h.
inline CExport export_into(const std::string& dir, const ExportModel& m, const Cases& c) {
  CExportOptions o;
  o.prefix = "rtm";
  o.sweep_points = std::size_t{1} << 20;
  CExport e = export_c(m, o);
  write_file(dir + "/rtm.h", e.header);
  write_file(dir + "/rtm.c", e.source);
  write_file(dir + "/cases.h", cases_header(c));
  return e;
}

// Host build: the exported C with the strict flags, the harness beside it.
// Returns the program's output ("" and a test failure if a step fails).
inline std::string host_build_and_run(const std::string& dir) {
  const std::string cc = RESOTHERM_HOST_CC;
  std::string log;
  const std::string build = cc + " " + strict_c_flags() + " -O2 -ffp-contract=off -I" + q(dir) + " -c " + q(dir + "/rtm.c") +
                            " -o " + q(dir + "/rtm.o") + " 2>&1 && " + cc + " " + strict_c_flags() +
                            " -O2 -I" + q(dir) + " " + q(target_dir() + "/harness_main.c") + " " + q(target_dir() + "/host_io.c") +
                            " " + q(dir + "/rtm.o") + " -o " + q(dir + "/harness") + " 2>&1";
  if (run(build, &log) != 0) {
    ADD_FAILURE() << "host build failed:\n" << log;
    return "";
  }
  std::string out;
  if (run(q(dir + "/harness"), &out) != 0) ADD_FAILURE() << "host harness failed";
  return out;
}

}  // namespace fwtest
