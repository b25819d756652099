// End to end on simulated gyros with known truth: calibrate on a chamber
// staircase, compensate a validation run under a changing temperature, and
// score the 10 s bias stability of the compensated rate against what the true
// model leaves (rate − true bias: the noise floor): within 25 % of the
// floor, and k within 2 %.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "resotherm/io/column_table.hpp"
#include "support/cli.hpp"
#include "support/gyro_generator.hpp"

namespace resotherm::test {
namespace {

constexpr double chamber_rate_hz = 1.0;
constexpr double validation_rate_hz = 5.0;
constexpr double validation_s = 4 * 3600.0;

struct Scenario {
  GyroTruth truth;
  Staircase chamber = paper_staircase();
  ColumnNames columns{};
  std::string extra_flags;  // column flags for calibrate/compensate
  // Validation: the chamber swings between these over the run (one sine period).
  double validation_low_c = 0.0, validation_high_c = 40.0;
};

struct Score {
  double k_hz_per_c = 0.0;
  int bias_order = 0;
  double floor = 0.0;        // stability(10 s) of rate − true bias
  double compensated = 0.0;  // stability(10 s) of rate_comp
  double raw = 0.0;          // stability(10 s) of the uncompensated rate
  std::string calibrate_out;
};

Score run_scenario(const Scenario& sc, unsigned seed) {
  const auto dir = scratch_dir();
  const GyroLog chamber = simulate_gyro(sc.truth, sc.chamber, sc.chamber.duration_s(), chamber_rate_hz, seed);
  write_gyro_csv(dir / "chamber.csv", chamber, sc.columns);
  const RunResult cal = run_resotherm("calibrate --input '" + (dir / "chamber.csv").string() + "' --out '" +
                                      (dir / "model.json").string() + "' " + sc.extra_flags);
  EXPECT_EQ(cal.status, 0) << cal.err;
  Score s;
  s.calibrate_out = cal.out;
  if (cal.status != 0) return s;
  const auto model = nlohmann::json::parse(read_file(dir / "model.json"));
  s.k_hz_per_c = model["thermometer"]["k_hz_per_c"].get<double>();
  s.bias_order = static_cast<int>(model["bias"]["coefficients"].size()) - 1;

  const double mid = 0.5 * (sc.validation_low_c + sc.validation_high_c);
  const double amp = 0.5 * (sc.validation_high_c - sc.validation_low_c);
  const ChamberProfile swing = [=](double t) { return mid - amp * std::cos(2.0 * M_PI * t / validation_s); };
  const GyroLog run = simulate_gyro(sc.truth, swing, validation_s, validation_rate_hz, seed + 1000);
  write_gyro_csv(dir / "run.csv", run, sc.columns);
  std::string comp_flags = "--freq-col " + sc.columns.freq + " --rate-col " + sc.columns.rate;
  const RunResult comp = run_resotherm("compensate --model '" + (dir / "model.json").string() + "' --input '" +
                                       (dir / "run.csv").string() + "' --out '" + (dir / "run_comp.csv").string() +
                                       "' " + comp_flags);
  EXPECT_EQ(comp.status, 0) << comp.err;
  if (comp.status != 0) return s;
  const io::ColumnTable t =
      io::read_columns((dir / "run_comp.csv").string(), {sc.columns.rate, "true_bias", "rate_comp"});
  std::vector<double> floor(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) floor[i] = t.values[0][i] - t.values[1][i];
  s.floor = stability(floor, validation_rate_hz);
  s.compensated = stability(t.values[2], validation_rate_hz);
  s.raw = stability(t.values[0], validation_rate_hz);
  return s;
}

void expect_quality(const Scenario& sc, const Score& s) {
  EXPECT_NEAR(s.k_hz_per_c / sc.truth.k_hz_per_c, 1.0, 0.02) << "k = " << s.k_hz_per_c;
  // The run must be a real test: uncompensated, the drift dwarfs the noise.
  EXPECT_GT(s.raw, 10.0 * s.floor);
  EXPECT_LE(s.compensated, 1.25 * s.floor) << "floor " << s.floor << ", compensated " << s.compensated;
  EXPECT_GE(s.compensated, 0.75 * s.floor);
  std::printf("  k %.6g (true %.6g, %+.2f %%), order %d, stability(10 s): raw %.4g, compensated %.4g, floor %.4g "
              "(ratio %.3f)\n",
              s.k_hz_per_c, sc.truth.k_hz_per_c, 100.0 * (s.k_hz_per_c / sc.truth.k_hz_per_c - 1.0), s.bias_order,
              s.raw, s.compensated, s.floor, s.compensated / s.floor);
}

TEST(CompensationQuality, PaperGyro) {
  Scenario sc;
  const Score s = run_scenario(sc, 1);
  std::printf("%s", s.calibrate_out.c_str());
  expect_quality(sc, s);
}

// A resonator whose frequency falls with temperature (k < 0).
TEST(CompensationQuality, NegativeK) {
  Scenario sc;
  sc.truth.k_hz_per_c = -0.21;
  sc.truth.f0_hz = 14250.0;
  sc.truth.bias_coefficients = {-300.0, 12.0, 0.15};
  const Score s = run_scenario(sc, 2);
  expect_quality(sc, s);
}

// A higher resonance frequency: 25 kHz, k scaled as eq. (7) predicts
// (15.65e-6/°C · f0 ≈ 0.39 Hz/°C).
TEST(CompensationQuality, HigherResonanceFrequency) {
  Scenario sc;
  sc.truth.f0_hz = 25000.0;
  sc.truth.k_hz_per_c = 0.39;
  const Score s = run_scenario(sc, 3);
  expect_quality(sc, s);
}

// f(T) with a small second-order term: 1e-5 Hz/°C² bows f by about 4.5 mHz
// (≈ 0.08 °C) from the best line over −10…50 °C, which a bias fitted against
// the chamber temperature would turn into ≈ 5 °/h of error. Fitted against
// T̂, the model stays exact in f. The true k is df/dT at 0 °C; the best line
// over the span has slope k + k2·40 °C (+0.75 %), inside the 2 %.
TEST(CompensationQuality, SecondOrderFrequency) {
  Scenario sc;
  sc.truth.k2_hz_per_c2 = 1e-5;
  const Score s = run_scenario(sc, 4);
  expect_quality(sc, s);
}

// A cubic bias: the order chosen from the data must reach 3.
TEST(CompensationQuality, CubicBias) {
  Scenario sc;
  sc.truth.bias_coefficients = {800.0, -20.0, 0.3, -0.01};
  const Score s = run_scenario(sc, 5);
  expect_quality(sc, s);
  EXPECT_GE(s.bias_order, 3);
}

// The resonator lags the chamber by 30 min (first-order). The soak is long
// enough for the frequency to settle (2.5 h ≈ 5 τ), but its first hour is
// transient: plateau detection must wait for the frequency, not the setpoint.
TEST(CompensationQuality, LaggingResonator) {
  Scenario sc;
  sc.truth.lag_tau_s = 1800.0;
  sc.chamber = paper_staircase(2.5 * 3600.0);
  const Score s = run_scenario(sc, 6);
  std::printf("%s", s.calibrate_out.c_str());
  expect_quality(sc, s);
}

// Column names that are not the defaults, passed by flag.
TEST(CompensationQuality, ColumnNamesByFlag) {
  Scenario sc;
  sc.columns = {"t", "T_chamber", "f_res", "omega_dps"};
  sc.extra_flags = "--time-col t --temp-col T_chamber --freq-col f_res --rate-col omega_dps";
  sc.truth.bias_coefficients = {0.4, -0.01, -7e-5};  // °/s
  sc.truth.rate_noise = 0.005;
  const Score s = run_scenario(sc, 7);
  expect_quality(sc, s);
}

}  // namespace
}  // namespace resotherm::test

namespace resotherm::test {
namespace {

// Soaks too short for the lag (1.5 h against τ = 30 min: the frequency still
// moves 0.017 °C/min at the end of each hold, and never settles for 900 s):
// calibrate warns, uses every hold's end, and the model still compensates;
// k suffers only from the unequal lag of the first (pre-soaked) plateau.
TEST(CompensationQuality, LagLongerThanTheSoaksAllow) {
  Scenario sc;
  sc.truth.lag_tau_s = 1800.0;
  sc.chamber = paper_staircase(1.5 * 3600.0);
  const Score s = run_scenario(sc, 8);
  std::printf("%s", s.calibrate_out.c_str());
  EXPECT_NE(s.calibrate_out.find("WARNING: only"), std::string::npos);
  expect_quality(sc, s);
}

}  // namespace
}  // namespace resotherm::test

namespace resotherm::test {
namespace {

// A staircase run downwards from room temperature, a noisier chamber sensor
// (0.1 °C) and a 20 min lag: plateaus are found whatever the direction.
TEST(CompensationQuality, DescendingStaircaseNoisyChamber) {
  Scenario sc;
  sc.truth.lag_tau_s = 1200.0;
  sc.truth.chamber_noise_c = 0.1;
  sc.chamber = Staircase{{50, 40, 30, 20, 10, 0, -10}, 2.0 * 3600.0, 0.5};
  const Score s = run_scenario(sc, 9);
  expect_quality(sc, s);
}

// The project's own simulator (another module, other physics: chamber → case
// → resonator lags, self-heating, bias instability, rate random walk, PLL
// quantisation): the paper's experiment, calibrate on paper-chamber,
// compensate paper-static, score against its truth column.
TEST(CompensationQuality, ProjectSimulatorPaperExperiment) {
  const auto dir = scratch_dir();
  const std::string d = "'" + dir.string() + "/";
  ASSERT_EQ(run_resotherm("simulate --scenario paper-chamber --seed 3 --out " + d + "chamber.csv'").status, 0);
  ASSERT_EQ(run_resotherm("simulate --scenario paper-static --seed 4 --out " + d + "run.csv'").status, 0);
  const RunResult cal = run_resotherm("calibrate --input " + d + "chamber.csv' --out " + d + "model.json'");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const RunResult comp = run_resotherm("compensate --model " + d + "model.json' --input " + d + "run.csv' --out " +
                                       d + "comp.csv'");
  ASSERT_EQ(comp.status, 0) << comp.err;
  const auto model = nlohmann::json::parse(read_file(dir / "model.json"));
  const double k = model["thermometer"]["k_hz_per_c"].get<double>();
  EXPECT_NEAR(k / 0.0536, 1.0, 0.02);  // paper eq. (18), the simulator's k
  const io::ColumnTable t = io::read_columns((dir / "comp.csv").string(), {"rate_dph", "true_bias_dph", "rate_comp"});
  std::vector<double> floor(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) floor[i] = t.values[0][i] - t.values[1][i];
  const double rate_hz = 10.0;  // paper-static samples at 10 Hz
  const double s_floor = stability(floor, rate_hz), s_comp = stability(t.values[2], rate_hz),
               s_raw = stability(t.values[0], rate_hz);
  std::printf("  simulator: k %.6g, stability(10 s): raw %.4g, compensated %.4g, floor %.4g (ratio %.3f)\n", k, s_raw,
              s_comp, s_floor, s_comp / s_floor);
  EXPECT_GT(s_raw, 2.0 * s_floor);  // the room drift matters before compensation
  EXPECT_LE(s_comp, 1.25 * s_floor);
}

}  // namespace
}  // namespace resotherm::test
