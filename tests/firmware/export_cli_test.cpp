// `resotherm export` end to end: simulate -> calibrate -> export -> gcc,
// against `resotherm compensate` on the simulated run; and the command-line
// contract (exit statuses, one-line errors naming the model, outputs untouched).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <map>

#include "firmware_test_support.hpp"

namespace {

using namespace fwtest;

std::string exe() { return q(RESOTHERM_EXE); }

TEST(ExportCli, SimulatedPaperChamberThroughExportedC) {
  const std::string dir = scratch("cli_chamber");
  std::string log;
  ASSERT_EQ(run(exe() + " simulate --scenario paper-chamber --out " + q(dir + "/chamber.csv") + " 2>&1", &log), 0) << log;
  ASSERT_EQ(run(exe() + " calibrate --input " + q(dir + "/chamber.csv") + " --out " + q(dir + "/model.json") + " 2>&1", &log), 0)
      << log;
  ASSERT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format c --prefix rtm --out " + q(dir) + " 2>&1", &log), 0)
      << log;
  const auto at = log.find("over the calibrated range ");
  ASSERT_NE(at, std::string::npos) << log;
  const double printed = std::strtod(log.c_str() + at + std::strlen("over the calibrated range "), nullptr);
  EXPECT_GT(printed, 0.0);
  EXPECT_LT(printed, 0.01);
  const std::string header = read_file(dir + "/rtm.h");
  EXPECT_NE(header.find("provenance.input: " + dir + "/chamber.csv"), std::string::npos);
  EXPECT_NE(header.find("rate °/h"), std::string::npos);

  // Every 8th simulated sample, its rate rounded to float (what the float
  // entry point takes), through `resotherm compensate` and the harness.
  std::istringstream sim(read_file(dir + "/chamber.csv"));
  std::string line;
  std::getline(sim, line);
  std::vector<std::string> cols;
  {
    std::istringstream hs(line);
    for (std::string v; std::getline(hs, v, ',');) cols.push_back(v);
  }
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  const std::size_t fcol = col("freq_hz"), rcol = col("rate_dph");
  ASSERT_LT(fcol, cols.size());
  ASSERT_LT(rcol, cols.size());
  const auto p = header.find("#define RTM_FREQ_REF_HZ ");
  ASSERT_NE(p, std::string::npos);
  const double f_ref = std::strtod(header.c_str() + p + std::strlen("#define RTM_FREQ_REF_HZ "), nullptr);
  Cases c;
  std::string csv = "freq_hz,rate_dph\n";
  char buf[96];
  for (std::size_t i = 0; std::getline(sim, line); ++i) {
    if (i % 8) continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) f.push_back(v);
    const double freq = std::strtod(f[fcol].c_str(), nullptr);
    const float rate = static_cast<float>(std::strtod(f[rcol].c_str(), nullptr));
    c.in64.push_back(freq);
    c.in32.push_back(static_cast<float>(freq - f_ref));
    c.rate.push_back(rate);
    std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", freq, static_cast<double>(rate));  // the float exactly
    csv += buf;
  }
  write_file(dir + "/in.csv", csv);
  write_file(dir + "/cases.h", cases_header(c));
  ASSERT_EQ(run(exe() + " compensate --model " + q(dir + "/model.json") + " --input " + q(dir + "/in.csv") + " --out " +
                    q(dir + "/comp.csv") + " 2>&1",
                &log),
            0)
      << log;
  std::vector<double> want;
  std::istringstream comp(read_file(dir + "/comp.csv"));
  std::getline(comp, line);
  while (std::getline(comp, line)) want.push_back(std::strtod(line.substr(line.rfind(',') + 1).c_str(), nullptr));
  ASSERT_EQ(want.size(), c.in64.size());
  const auto rows = parse_rows(host_build_and_run(dir), false);
  ASSERT_EQ(rows.size(), c.in64.size());
  double worst32 = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].f64, want[i]) << "case " << i;
    if (rows[i].in64) worst32 = std::max(worst32, std::fabs(static_cast<double>(rows[i].f32) - want[i]));
  }
  EXPECT_LE(worst32, 0.01);
  std::printf("[measured] simulated paper chamber (%zu samples): export printed %.3g °/h, measured f32 max %.3g °/h\n",
              rows.size(), printed, worst32);
}

TEST(ExportCli, RefusalIsOneLineExitOneAndLeavesOutputsAlone) {
  const std::string dir = scratch("cli_refuse");
  write_file(dir + "/model.json",
             R"({"format":"resotherm-model","version":1,"thermometer":{"k_hz_per_c":0.05,"f0_hz":4000},)"
             R"("bias":{"coefficients":[1,2]},"range":{"freq_min_hz":3999,"freq_max_hz":4001}})");
  std::filesystem::create_directories(dir + "/out");
  write_file(dir + "/out/resotherm_model.params", "keep me\n");
  std::string log;
  EXPECT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format px4-params --out " + q(dir + "/out") + " 2>&1", &log), 1);
  EXPECT_NE(log.find(dir + "/model.json: cannot export as px4-params: PX4 compensates against its IMU's temperature sensor"),
            std::string::npos)
      << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_EQ(read_file(dir + "/out/resotherm_model.params"), "keep me\n");
  EXPECT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format ardupilot-params --out " + q(dir + "/out") + " 2>&1", &log), 1);

  EXPECT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format c --prefix 9x --out " + q(dir + "/out") + " 2>&1", &log), 2);
  EXPECT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format hex --out " + q(dir + "/out") + " 2>&1", &log), 2);

  // No range recorded: no calibrated range to re-expand about.
  write_file(dir + "/norange.json",
             R"({"format":"resotherm-model","version":1,"thermometer":{"k_hz_per_c":0.05,"f0_hz":4000},"bias":{"coefficients":[1]}})");
  EXPECT_EQ(run(exe() + " export --model " + q(dir + "/norange.json") + " --format c --out " + q(dir + "/out") + " 2>&1", &log), 1);
  EXPECT_NE(log.find("calibrated range"), std::string::npos) << log;
}

TEST(ExportCli, JsonIsTheModelVerbatim) {
  const std::string dir = scratch("cli_json");
  const std::string text =
      "{\"format\":\"resotherm-model\",\"version\":1,\"thermometer\":{\"k_hz_per_c\":0.05,\"f0_hz\":4000},\n"
      " \"bias\":{\"coefficients\":[1,2]},\"range\":{\"freq_min_hz\":3999,\"freq_max_hz\":4001}, \"note\": \"kept\"}\n";
  write_file(dir + "/model.json", text);
  std::string log;
  ASSERT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --out " + q(dir + "/o") + " --prefix copy 2>&1", &log), 0) << log;
  EXPECT_EQ(read_file(dir + "/o/copy.json"), text);
}

// A three-axis die-sensor model in °/s; axis gz_dps of order 5 (PX4's and
// ArduPilot's cubic cannot hold it).
const char* three_axis_model = R"({"format": "resotherm-model", "version": 2, "method": "ramp",
    "units": {"rate": "°/s", "temperature": "°C"}, "provenance": {"device_id": 2293768},
    "axes": [
    {"name": "gx_dps", "rate_col": "gx_dps", "sensor_col": "temp_c", "thermometer": {"kind": "sensor"},
     "bias": {"coefficients": [-0.407, 0.019127]}, "range": {"temp_hat_min_c": 12.98, "temp_hat_max_c": 49.36}},
    {"name": "gy_dps", "rate_col": "gy_dps", "sensor_col": "temp_c", "thermometer": {"kind": "sensor"},
     "bias": {"coefficients": [-0.821, 0.01286, -2e-4]}, "range": {"temp_hat_min_c": 12.98, "temp_hat_max_c": 49.36}},
    {"name": "gz_dps", "rate_col": "gz_dps", "sensor_col": "temp_c", "thermometer": {"kind": "sensor"},
     "bias": {"coefficients": [-0.2339, -0.001489, 3e-5, 1e-6, -4e-8, 5e-10]},
     "range": {"temp_hat_min_c": 12.98, "temp_hat_max_c": 49.36}}]})";

// The model's bias of each axis at die temperatures t (°/s), from
// `resotherm compensate` on a zero rate: what each exported slot must equal.
std::vector<std::vector<double>> compensated_bias(const std::string& dir, const std::vector<double>& t) {
  std::string csv = "temp_c,gx_dps,gy_dps,gz_dps\n";
  for (double v : t) csv += fmt::format("{:.17g},0,0,0\n", v);
  write_file(dir + "/grid.csv", csv);
  std::string log;
  EXPECT_EQ(run(exe() + " compensate --model " + q(dir + "/model.json") + " --input " + q(dir + "/grid.csv") +
                    " --out " + q(dir + "/grid_comp.csv") + " 2>&1", &log), 0) << log;
  std::vector<std::vector<double>> q(3);
  std::istringstream in(read_file(dir + "/grid_comp.csv"));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> f;
    std::istringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) f.push_back(std::strtod(v.c_str(), nullptr));
    for (std::size_t a = 0; a < 3; ++a) q[a].push_back(-f[4 + a]);  // rate_comp = 0 - q
  }
  return q;
}

std::map<std::string, double> param_values(const std::string& text, char sep, std::size_t name_at) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string v; std::getline(ls, v, sep);) f.push_back(v);
    out[f.at(name_at)] = std::strtod(f.at(name_at + 1).c_str(), nullptr);
  }
  return out;
}

// The worst loss `export` printed for the axis it refitted to a cubic.
double printed_worst_loss(const std::string& log) {
  const auto at = log.find("°/s rms, ");
  EXPECT_NE(at, std::string::npos) << log;
  return at == std::string::npos ? 0.0 : std::strtod(log.c_str() + at + std::strlen("°/s rms, "), nullptr);
}

double span_of(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
}

TEST(ExportCli, ThreeAxisModelToPx4EveryAxisInItsSlot) {
  const std::string dir = scratch("cli_three_px4");
  write_file(dir + "/model.json", three_axis_model);
  std::string log;
  ASSERT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format px4-params --out " + q(dir) + " 2>&1", &log), 0)
      << log;
  EXPECT_NE(log.find("axis 'gx_dps' -> gyro x"), std::string::npos) << log;
  EXPECT_NE(log.find("axis 'gz_dps' -> gyro z; order 5 bias replaced by its best cubic"), std::string::npos) << log;
  const double z_loss = printed_worst_loss(log);
  const auto p = param_values(read_file(dir + "/resotherm_model.params"), '\t', 2);
  EXPECT_EQ(p.at("TC_G0_ID"), 2293768.0);  // from the model's provenance
  std::vector<double> t;
  for (int i = 0; i <= 400; ++i) t.push_back(12.98 + (49.36 - 12.98) * i / 400.0);
  const auto want = compensated_bias(dir, t);
  const double deg = std::acos(-1.0) / 180.0, tref = p.at("TC_G0_TREF");
  for (int a = 0; a < 3; ++a) {
    double worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double dt = std::clamp(t[i], p.at("TC_G0_TMIN"), p.at("TC_G0_TMAX")) - tref;
      double offset = 0.0;
      for (int k = 3; k >= 0; --k) offset = offset * dt + p.at(fmt::format("TC_G0_X{}_{}", k, a));
      worst = std::max(worst, std::fabs(offset / deg - want[a][i]));
    }
    // x, y are cubics already: to float precision; z loses what its cubic
    // cannot hold, and no more than `export` said (to its 3 digits).
    EXPECT_LE(worst, (a < 2 ? 0.0 : 1.005 * z_loss) + 1e-6 * span_of(want[a])) << "axis " << a;
    std::printf("[measured] PX4 slot %d: worst |offset - model| %.3g deg/s = %.3g of the bias range\n", a, worst,
                worst / span_of(want[a]));
  }
  // --axis picks one model axis by name, into its own slot; a name the model lacks is refused.
  ASSERT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format px4-params --axis gy_dps --prefix one --out " +
                    q(dir) + " 2>&1", &log), 0) << log;
  const auto one = param_values(read_file(dir + "/one.params"), '\t', 2);
  EXPECT_EQ(one.count("TC_G0_X1_1"), 1u);
  EXPECT_EQ(one.count("TC_G0_X1_0") + one.count("TC_G0_X1_2"), 0u);
  EXPECT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format px4-params --axis x --out " + q(dir + "/no") +
                    " 2>&1", &log), 2);
  EXPECT_NE(log.find("the model has no axis 'x' (its axes: 'gx_dps', 'gy_dps', 'gz_dps')"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir + "/no"));
}

TEST(ExportCli, ThreeAxisModelToArduPilotEveryAxisInItsSlot) {
  const std::string dir = scratch("cli_three_ap");
  write_file(dir + "/model.json", three_axis_model);
  std::string log;
  ASSERT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format ardupilot-params --out " + q(dir) + " 2>&1", &log),
            0) << log;
  const double z_loss = printed_worst_loss(log);
  const auto p = param_values(read_file(dir + "/resotherm_model.param"), ',', 0);
  std::vector<double> t;
  for (int i = 0; i <= 400; ++i) t.push_back(12.98 + (49.36 - 12.98) * i / 400.0);
  const auto want = compensated_bias(dir, t);
  const double deg = std::acos(-1.0) / 180.0;
  for (int a = 0; a < 3; ++a) {
    const char axis = "XYZ"[a];
    auto poly = [&](double td) {
      return (p.at(fmt::format("INS_TCAL1_GYR1_{}", axis)) +
              (p.at(fmt::format("INS_TCAL1_GYR2_{}", axis)) + p.at(fmt::format("INS_TCAL1_GYR3_{}", axis)) * td) * td) * td * 1e-6;
    };
    // The boot offsets at T_cal hold the model's q(T_cal); the polynomial the rest.
    const std::size_t cal = 94;  // t[94] ≈ 21.5 °C
    double worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double removed = want[a][cal] * deg + poly(t[i] - 35.0) - poly(t[cal] - 35.0);
      worst = std::max(worst, std::fabs(removed / deg - want[a][i]));
    }
    // z: the cubic's loss at T and at T_cal, each at most what `export` said.
    EXPECT_LE(worst, (a < 2 ? 0.0 : 2 * 1.005 * z_loss) + 1e-6 * span_of(want[a])) << "axis " << a;
  }
}

TEST(ExportCli, ThreeAxisModelToCOneFunctionSetPerAxis) {
  const std::string dir = scratch("cli_three_c");
  write_file(dir + "/model.json", three_axis_model);
  std::string log;
  ASSERT_EQ(run(exe() + " export --model " + q(dir + "/model.json") + " --format c --prefix imu --out " + q(dir) + " 2>&1", &log), 0)
      << log;
  std::vector<double> t;
  for (int i = 0; i <= 40; ++i) t.push_back(12.98 + (49.36 - 12.98) * i / 40.0);
  const auto want = compensated_bias(dir, t);
  // All three pairs compiled and linked together (no clashing names), each
  // axis's double entry point against the command.
  std::string main_c = "#include <stdio.h>\n#include \"imu_gx_dps.h\"\n#include \"imu_gy_dps.h\"\n#include \"imu_gz_dps.h\"\n"
                       "int main(void) {\n  static const double t[] = {";
  for (double v : t) main_c += fmt::format("{:.17g},", v);
  main_c += "};\n  for (unsigned i = 0; i < sizeof t / sizeof t[0]; ++i)\n"
            "    printf(\"%.17g %.17g %.17g\\n\", -imu_gx_dps_compensate_sensor_f64(t[i], 0.0),\n"
            "           -imu_gy_dps_compensate_sensor_f64(t[i], 0.0), -imu_gz_dps_compensate_sensor_f64(t[i], 0.0));\n  return 0;\n}\n";
  write_file(dir + "/main.c", main_c);
  ASSERT_EQ(run(std::string(RESOTHERM_HOST_CC) + " -std=c99 -Wall -Wextra -Werror -o " + q(dir + "/three") + " " + q(dir + "/main.c") +
                    " " + q(dir + "/imu_gx_dps.c") + " " + q(dir + "/imu_gy_dps.c") + " " + q(dir + "/imu_gz_dps.c") + " 2>&1", &log), 0)
      << log;
  ASSERT_EQ(run(q(dir + "/three"), &log), 0);
  std::istringstream in(log);
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      double v = 0.0;
      ASSERT_TRUE(in >> v);
      EXPECT_NEAR(v, want[a][i], 1e-12 * span_of(want[a])) << "axis " << a << " at " << t[i] << " °C";
    }
}

}  // namespace
