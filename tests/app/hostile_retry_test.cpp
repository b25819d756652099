// Hostile options found by trying every command with huge, tiny, NaN and
// negative values: each is a one-line refusal and a
// non-zero exit, and the output already there is left as it was.
#include <gtest/gtest.h>

#include <string>

#include "app/report_fixture.hpp"
#include "support/cli.hpp"

using namespace resotherm::test;
namespace fs = std::filesystem;

namespace {

void expect_one_line_refusal(const RunResult& r, const std::string& what) {
  EXPECT_NE(r.status, 0) << what;
  EXPECT_NE(r.status, -1) << what << ": killed by a signal";
  EXPECT_FALSE(r.err.empty()) << what;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << what << ": not one line: " << r.err;
}

}  // namespace

// A denormal plateau window made 10^324 windows: calibrate never ended (the
// test timed out). Now plateau detection gives up at once and the whole log
// is calibrated by the ramp method, as for any log without settled holds.
TEST(HostileOptions, CalibrateWithAPlateauWindowFarShorterThanTheSampleIntervalEnds) {
  const auto dir = scratch_dir();
  write_file(dir / "chamber.csv", fixture_chamber_csv());
  for (const char* window : {"1e-320", "1e-9", "0.01"}) {
    const RunResult r = run_resotherm("calibrate --input " + q(dir / "chamber.csv") + " --out " + q(dir / "model.json") +
                                      " --window-s " + window);
    ASSERT_EQ(r.status, 0) << window << ": " << r.err;
    EXPECT_NE(read_file(dir / "model.json").find("\"method\": \"ramp\""), std::string::npos) << window;
  }
}

// An output that is a symlink loop or a dangling link was replaced by a
// regular file (exit 0): the link is an existing file, so it stays.
TEST(HostileOutputs, AnOutputThatIsABrokenSymlinkIsRefusedAndKept) {
  const auto dir = scratch_dir();
  write_file(dir / "chamber.csv", fixture_chamber_csv());
  write_file(dir / "model.json", fixture_model_json());
  write_file(dir / "run.csv", fixture_run_csv(100, 1.0));
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  fs::create_symlink("missing/nowhere.csv", dir / "dangling");
  for (const char* link : {"loop_a", "dangling"}) {
    for (const std::string& c : {"compensate --model " + q(dir / "model.json") + " --input " + q(dir / "run.csv") + " --out ",
                                 "calibrate --input " + q(dir / "chamber.csv") + " --out ",
                                 std::string("simulate --scenario paper-static --duration 10 --out ")}) {
      const RunResult r = run_resotherm(c + q(dir / link));
      expect_one_line_refusal(r, c + link);
      EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
      EXPECT_TRUE(fs::is_symlink(dir / link)) << c << link << " replaced the link";
    }
  }
  EXPECT_EQ(fs::read_symlink(dir / "dangling"), fs::path("missing/nowhere.csv"));
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

// --tau inf passed the check (inf > 0) and failed later as bad data (exit 1)
// with "tau must be > 0 s".
TEST(HostileOptions, StabilityTauInfIsBadUsage) {
  const auto dir = scratch_dir();
  write_file(dir / "run.csv", fixture_run_csv(100, 1.0));
  for (const char* tau : {"inf", "-inf", "nan", "0", "-1"}) {
    const RunResult r = run_resotherm("stability --input " + q(dir / "run.csv") + " --col rate_dph --tau " + tau);
    EXPECT_EQ(r.status, 2) << tau << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
}

// --report naming a file: the model was written, then the report failed
// (exit 1 with the model replaced).
TEST(HostileOutputs, CalibrateWithAReportThatIsAFileChangesNothing) {
  const auto dir = scratch_dir();
  write_file(dir / "chamber.csv", fixture_chamber_csv());
  const std::string previous = "previous contents, must survive\n";
  write_file(dir / "model.json", previous);
  write_file(dir / "notes.txt", previous);
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "chamber.csv") + " --out " + q(dir / "model.json") +
                                    " --report " + q(dir / "notes.txt"));
  expect_one_line_refusal(r, "--report notes.txt");
  EXPECT_EQ(read_file(dir / "model.json"), previous);
  EXPECT_EQ(read_file(dir / "notes.txt"), previous);
}

// The "no column" message listed every header name whole: a 100 MB name made
// a 100 MB message, and a quoted name with a line break made two lines.
TEST(HostileFiles, ANoColumnMessageStaysShortWhateverTheHeaderHolds) {
  const auto dir = scratch_dir();
  write_file(dir / "huge.csv", "time_s," + std::string(1 << 20, 'a') + "\n0,1\n1,2\n");
  write_file(dir / "broken.csv", "time_s,\"ra\nte\",\"x\"\"y\"\n0,1,2\n1,2,3\n");
  for (const char* name : {"huge.csv", "broken.csv"}) {
    for (const std::string& c : {std::string("stability --col rate_dph --input "), std::string("adev --col rate_dph --input "),
                                 std::string("fit --x time_s --y rate_dph --input ")}) {
      const RunResult r = run_resotherm(c + q(dir / name));
      expect_one_line_refusal(r, c + name);
      EXPECT_LT(r.err.size(), 4096u) << c << name;
      EXPECT_NE(r.err.find("no column 'rate_dph'"), std::string::npos) << r.err.substr(0, 300);
    }
  }
}

// `--seed -1` wrapped to 2^64 - 1 and ran; `fit --order 1000000` sized a
// million-column design matrix before failing as bad data (exit 1). Both
// are bad usage now, refused before any work.
TEST(HostileOptions, ANegativeSeedAndAHugeFitOrderAreBadUsage) {
  const auto dir = scratch_dir();
  write_file(dir / "chamber.csv", fixture_chamber_csv());
  const fs::path out = dir / "sim.csv";
  write_file(out, "kept\n");
  const RunResult seed = run_resotherm("simulate --scenario paper-static --duration 10 --seed -1 --out " + q(out));
  EXPECT_EQ(seed.status, 2) << seed.err;
  expect_one_line_refusal(seed, "--seed -1");
  EXPECT_EQ(read_file(out), "kept\n");
  for (const char* order : {"21", "1000000", "99999999999"}) {
    const RunResult r = run_resotherm("fit --input " + q(dir / "chamber.csv") +
                                      " --x chamber_temp_c --y freq_hz --order " + order);
    EXPECT_EQ(r.status, 2) << order << ": " << r.err;
    expect_one_line_refusal(r, std::string("--order ") + order);
  }
  const RunResult ok = run_resotherm("fit --input " + q(dir / "chamber.csv") + " --x chamber_temp_c --y freq_hz --order 2");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// PX4's TC_G{n}_ID is an INT32 parameter: a device id outside it was
// written into the parameter file (exit 0) and could never match a sensor.
TEST(HostileOptions, APx4DeviceIdOutsideInt32IsBadUsage) {
  const auto dir = scratch_dir();
  write_file(dir / "model.json", fixture_model_json());
  for (const char* id : {"2147483648", "-2147483649", "99999999999999999999"}) {
    const RunResult r = run_resotherm("export --model " + q(dir / "model.json") + " --format px4-params --out " +
                                      q(dir / "params") + " --device-id " + id);
    EXPECT_EQ(r.status, 2) << id << ": " << r.err;
    expect_one_line_refusal(r, std::string("--device-id ") + id);
    EXPECT_FALSE(fs::exists(dir / "params")) << id;
  }
}
