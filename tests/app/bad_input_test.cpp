// Bad input to calibrate and compensate (docs/cli-contract.md): every case
// exits non-zero with a one-line message that names the file (and the line
// and column where a row is at fault), never crashes, and leaves a file that
// already sits at --out exactly as it was.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "support/cli.hpp"
#include "support/gyro_generator.hpp"

namespace resotherm::test {
namespace {

const std::string previous_out = "previous contents, must survive\n";

// A valid chamber log (3 plateaus) small enough to edit by hand.
std::string valid_log() {
  GyroTruth g;
  const Staircase chamber{{0, 20, 40}, 3600.0, 1.0};
  const GyroLog log = simulate_gyro(g, chamber, chamber.duration_s(), 0.2, 11);
  return gyro_csv(log);  // in memory: ctest runs cases in parallel processes
}

// Replaces line `line` (1-based) of `text` by `replacement`.
std::string with_line(const std::string& text, std::size_t line, const std::string& replacement) {
  std::size_t begin = 0;
  for (std::size_t i = 1; i < line; ++i) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  return text.substr(0, begin) + replacement + text.substr(end);
}

// Line `line` of the valid log with cell `col` (0-based) replaced.
std::string with_cell(std::size_t line, std::size_t col, const std::string& cell) {
  const std::string text = valid_log();
  std::size_t begin = 0;
  for (std::size_t i = 1; i < line; ++i) begin = text.find('\n', begin) + 1;
  std::string row = text.substr(begin, text.find('\n', begin) - begin);
  std::size_t a = 0;
  for (std::size_t i = 0; i < col; ++i) a = row.find(',', a) + 1;
  std::size_t b = row.find(',', a);
  if (b == std::string::npos) b = row.size();
  row = row.substr(0, a) + cell + row.substr(b);
  return with_line(text, line, row);
}

struct BadCase {
  std::string name;
  std::function<std::string()> input;  // file contents (ignored when missing_file)
  std::string expect;                  // substring of the message
  bool missing_file = false;
};

std::vector<BadCase> row_and_file_cases() {
  return {
      {"missing_file", [] { return std::string(); }, "cannot open", true},
      {"empty_file", [] { return std::string(); }, "empty file"},
      {"header_only", [] { return std::string("time_s,chamber_temp_c,freq_hz,rate_dph,resonator_temp_c,true_bias\n"); },
       "header only"},
      {"missing_column", [] { return with_line(valid_log(), 1, "time_s,chamber_temp_c,frequency,rate_dph,resonator_temp_c,true_bias"); },
       "no column 'freq_hz'"},
      {"non_numeric_cell", [] { return with_cell(7, 2, "abc"); }, ":7:"},
      {"empty_cell", [] { return with_cell(8, 3, ""); }, ":8:"},
      {"nan_cell", [] { return with_cell(9, 2, "nan"); }, ":9:"},
      {"infinite_cell", [] { return with_cell(10, 3, "-inf"); }, ":10:"},
      {"out_of_range_cell", [] { return with_cell(11, 2, "1e999"); }, ":11:"},
      {"short_row", [] { return with_line(valid_log(), 12, "55,20,3838.5"); }, ":12:"},
      {"binary_garbage",
       [] {
         std::string g = "\x7f" "ELF\x02\x01\x01";
         for (int i = 0; i < 300; ++i) g += static_cast<char>((i * 37 + 11) % 256);
         return g;
       },
       "binary"},
  };
}

void expect_clean_failure(const RunResult& r, const std::string& expect, const std::filesystem::path& out) {
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.status, -1) << "crashed";
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << "message: " << r.err;
  EXPECT_EQ(read_file(out), previous_out);
  std::size_t leftovers = 0;
  for (const auto& e : std::filesystem::directory_iterator(out.parent_path()))
    if (e.path().filename().string().find(".tmp") != std::string::npos) ++leftovers;
  EXPECT_EQ(leftovers, 0u) << "temporary output left behind";
}

class CalibrateBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CalibrateBadInput, FailsCleanly) {
  const BadCase& c = GetParam();
  const auto dir = scratch_dir();
  if (!c.missing_file) write_file(dir / "in.csv", c.input());
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "'");
  expect_clean_failure(r, c.expect, dir / "model.json");
}

class CompensateBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CompensateBadInput, FailsCleanly) {
  const BadCase& c = GetParam();
  const auto dir = scratch_dir();
  write_file(dir / "model.json",
             R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47},
                 "bias": {"coefficients": [1469.5, -36.92, -0.25]}})");
  if (!c.missing_file) write_file(dir / "in.csv", c.input());
  write_file(dir / "out.csv", previous_out);
  const RunResult r = run_resotherm("compensate --model '" + (dir / "model.json").string() + "' --input '" +
                                    (dir / "in.csv").string() + "' --out '" + (dir / "out.csv").string() + "'");
  expect_clean_failure(r, c.expect, dir / "out.csv");
}

std::string case_name(const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Cases, CalibrateBadInput, ::testing::ValuesIn(row_and_file_cases()), case_name);
INSTANTIATE_TEST_SUITE_P(Cases, CompensateBadInput, ::testing::ValuesIn(row_and_file_cases()), case_name);

// Time going backwards: calibrate needs a time series; compensate checks the
// time column when the input has one.
TEST(CalibrateBadInput, TimeGoingBackwards) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", with_cell(20, 0, "3"));
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "'");
  expect_clean_failure(r, ":20:", dir / "model.json");
  EXPECT_NE(r.err.find("time"), std::string::npos);
}

TEST(CompensateBadInput, TimeGoingBackwards) {
  const auto dir = scratch_dir();
  write_file(dir / "model.json",
             R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47},
                 "bias": {"coefficients": [1469.5]}})");
  write_file(dir / "in.csv", with_cell(20, 0, "3"));
  write_file(dir / "out.csv", previous_out);
  const RunResult r = run_resotherm("compensate --model '" + (dir / "model.json").string() + "' --input '" +
                                    (dir / "in.csv").string() + "' --out '" + (dir / "out.csv").string() + "'");
  expect_clean_failure(r, ":20:", dir / "out.csv");
  EXPECT_NE(r.err.find("time"), std::string::npos);
}

// Without a reference temperature there is no thermometer to fit.
TEST(CalibrateBadInput, NoTemperatureColumn) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", with_line(valid_log(), 1, "time_s,case_temp_c,freq_hz,rate_dph,resonator_temp_c,true_bias"));
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "'");
  expect_clean_failure(r, "no column 'chamber_temp_c'", dir / "model.json");
  EXPECT_NE(r.err.find("--temp-col"), std::string::npos) << r.err;
}

// A chamber log at one temperature cannot calibrate a thermometer.
TEST(CalibrateBadInput, SingleTemperature) {
  const auto dir = scratch_dir();
  const GyroLog log = simulate_gyro(GyroTruth{}, [](double) { return 25.0; }, 4 * 3600.0, 1.0, 12);
  write_gyro_csv(dir / "in.csv", log);
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "'");
  expect_clean_failure(r, "need at least 2 temperature plateaus", dir / "model.json");
}

// A table of points at one temperature, likewise.
TEST(CalibrateBadInput, PointsAtOneTemperature) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", "chamber_temp_c,freq_hz,rate_dph\n25,3838.81,500\n25,3838.82,501\n25,3838.80,499\n");
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "'");
  expect_clean_failure(r, "need at least 2 temperature plateaus", dir / "model.json");
}

TEST(CalibrateBadInput, BiasOrderNotANumber) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "' --bias-order two");
  EXPECT_EQ(r.status, 2);  // bad usage
  expect_clean_failure(r, "--bias-order", dir / "model.json");
}

TEST(CalibrateBadInput, ARateColumnNamedTwice) {
  // Two axes on one column made a model whose compensated output had the
  // same column twice, which resotherm then refused to read.
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "' --rate-col rate_dph,rate_dph");
  EXPECT_EQ(r.status, 2);
  expect_clean_failure(r, "--rate-col: column 'rate_dph' named twice", dir / "model.json");
  // One column in two parts: --temp-col freq_hz fitted k = 1 ± 0, exit 0.
  for (const auto& [option, message] :
       {std::pair{"--temp-col freq_hz", "column 'freq_hz' is given as both --temp-col and --freq-col"},
        std::pair{"--rate-col freq_hz", "column 'freq_hz' is given as both --freq-col and --rate-col"},
        std::pair{"--method ramp --temp-col time_s", "column 'time_s' is given as both --time-col and --temp-col"}}) {
    const RunResult two = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                        (dir / "model.json").string() + "' " + option);
    EXPECT_EQ(two.status, 2) << option;
    expect_clean_failure(two, message, dir / "model.json");
  }
}

TEST(CalibrateBadInput, BiasOrderTooHighForThePoints) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());  // 3 plateaus: order 3 needs 4
  write_file(dir / "model.json", previous_out);
  const RunResult r = run_resotherm("calibrate --input '" + (dir / "in.csv").string() + "' --out '" +
                                    (dir / "model.json").string() + "' --bias-order 3");
  expect_clean_failure(r, "needs at least 4 calibration points", dir / "model.json");
}

// Model files: truncated, foreign, missing.
struct ModelCase {
  std::string name, text, expect;
};

class CompensateBadModel : public ::testing::TestWithParam<ModelCase> {};

TEST_P(CompensateBadModel, FailsCleanly) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  if (GetParam().name != "missing") write_file(dir / "model.json", GetParam().text);
  write_file(dir / "out.csv", previous_out);
  const RunResult r = run_resotherm("compensate --model '" + (dir / "model.json").string() + "' --input '" +
                                    (dir / "in.csv").string() + "' --out '" + (dir / "out.csv").string() + "'");
  expect_clean_failure(r, GetParam().expect, dir / "out.csv");
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CompensateBadModel,
    ::testing::Values(
        ModelCase{"truncated", R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 0.05)",
                  "not valid JSON"},
        ModelCase{"foreign", R"({"type": "FeatureCollection", "features": []})", "not a resotherm model"},
        ModelCase{"csv_instead", "time_s,freq_hz\n0,3838\n", "not valid JSON"},
        ModelCase{"zero_k", R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 0, "f0_hz": 1},
                               "bias": {"coefficients": [1]}})",
                  "k_hz_per_c is zero"},
        // Found by a hostile-input review: each was taken and compensated wrongly, exit 0.
        ModelCase{"no_coefficients", R"({"format": "resotherm-model", "version": 1,
                   "thermometer": {"k_hz_per_c": 0.05, "f0_hz": 1}, "bias": {"coefficients": []}})",
                  "bias.coefficients is empty"},
        ModelCase{"order_mismatch", R"({"format": "resotherm-model", "version": 1,
                   "thermometer": {"k_hz_per_c": 0.05, "f0_hz": 1}, "bias": {"coefficients": [1, 2], "order": 5}})",
                  "bias.order 5 does not match its 2 coefficients"},
        ModelCase{"inverted_range", R"({"format": "resotherm-model", "version": 1,
                   "thermometer": {"k_hz_per_c": 0.05, "f0_hz": 1}, "bias": {"coefficients": [1]},
                   "range": {"freq_min_hz": 3840.2, "freq_max_hz": 3836.9}})",
                  "range.freq_min_hz is above range.freq_max_hz"},
        ModelCase{"range_not_an_object", R"({"format": "resotherm-model", "version": 1,
                   "thermometer": {"k_hz_per_c": 0.05, "f0_hz": 1}, "bias": {"coefficients": [1]}, "range": 5})",
                  "model has no \"range\" object"},
        ModelCase{"same_axis_twice", R"({"format": "resotherm-model", "version": 2, "axes": [
                   {"rate_col": "rate_dph", "thermometer": {"kind": "frequency", "k_hz_per_c": 0.05, "f0_hz": 1},
                    "bias": {"coefficients": [1]}},
                   {"rate_col": "rate_dph", "thermometer": {"kind": "frequency", "k_hz_per_c": 0.05, "f0_hz": 1},
                    "bias": {"coefficients": [1]}}]})",
                  "axes 0 and 1 both compensate column 'rate_dph'"},
        ModelCase{"too_many_coefficients", R"({"format": "resotherm-model", "version": 1,
                   "thermometer": {"k_hz_per_c": 0.05, "f0_hz": 1}, "bias": {"coefficients": [1,2,3,4,5,6,7,8,9]}})",
                  "model.json: model has 9 bias coefficients; the compensator holds at most 8"},
        ModelCase{"missing", "", "cannot open"}),
    [](const ::testing::TestParamInfo<ModelCase>& info) { return info.param.name; });

TEST(CompensateBadInput, OutputColumnAlreadyThere) {
  const auto dir = scratch_dir();
  write_file(dir / "model.json",
             R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47},
                 "bias": {"coefficients": [1469.5]}})");
  write_file(dir / "in.csv", "freq_hz,rate_dph,rate_comp\n3838,600,1\n");
  write_file(dir / "out.csv", previous_out);
  const RunResult r = run_resotherm("compensate --model '" + (dir / "model.json").string() + "' --input '" +
                                    (dir / "in.csv").string() + "' --out '" + (dir / "out.csv").string() + "'");
  expect_clean_failure(r, "already has a column 'rate_comp'", dir / "out.csv");
}

}  // namespace
}  // namespace resotherm::test
