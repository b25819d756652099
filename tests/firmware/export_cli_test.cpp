// `resotherm export` end to end: simulate -> calibrate -> export -> gcc,
// against `resotherm compensate` on the simulated run; and the command-line
// contract (exit statuses, one-line errors naming the model, outputs untouched).
#include <gtest/gtest.h>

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

}  // namespace
