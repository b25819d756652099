// --delimiter on every command that reads a CSV: a '|' file, which
// the header detection (',', ';', tab) does not guess, is read when it is
// forced; a bad value is bad usage (exit 2, one line), before any file is
// touched.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "app/report_fixture.hpp"
#include "support/cli.hpp"

using namespace resotherm::test;
namespace fs = std::filesystem;

namespace {

std::string piped(std::string csv) {
  std::replace(csv.begin(), csv.end(), ',', '|');
  return csv;
}

struct PipeFiles {
  fs::path dir, chamber, run, model, profile;
};

PipeFiles write_pipe_files() {
  PipeFiles f;
  f.dir = scratch_dir();
  f.chamber = f.dir / "chamber.psv";
  f.run = f.dir / "run.psv";
  f.model = f.dir / "model.json";
  f.profile = f.dir / "profile.psv";
  write_file(f.chamber, piped(fixture_chamber_csv()));
  write_file(f.run, piped(fixture_run_csv(600, 1.0)));
  write_file(f.model, fixture_model_json());
  write_file(f.profile, "time_s|temp_c\n0|20\n60|25\n120|25\n");
  return f;
}

// Each command reading a CSV, with its output (a file or a folder) last.
std::vector<std::string> commands(const PipeFiles& f) {
  return {
      "calibrate --input " + q(f.chamber) + " --out " + q(f.dir / "out.json"),
      "fit --input " + q(f.chamber) + " --x chamber_temp_c --y freq_hz",
      "report --model " + q(f.model) + " --chamber " + q(f.chamber) + " --run " + q(f.run) + " --out " +
          q(f.dir / "report"),
      "simulate --scenario paper-static --duration 100 --profile " + q(f.profile) + " --out " + q(f.dir / "sim.csv"),
      "compensate --model " + q(f.model) + " --input " + q(f.run) + " --out " + q(f.dir / "comp.csv"),
      "stability --input " + q(f.run) + " --col rate_dph --tau 10",
      "adev --input " + q(f.run) + " --col rate_dph --taus 1,10",
      "batch --input-dir " + q(f.chamber.parent_path()) + " --pattern " + q(f.chamber.filename()) + " --db " +
          q("sqlite:" + (f.dir / "lot.db").string()),
  };
}

}  // namespace

TEST(DelimiterOption, EveryCommandThatReadsACsvReadsAForcedPipeDelimiter) {
  const PipeFiles f = write_pipe_files();
  for (const std::string& c : commands(f)) {
    const RunResult guessed = run_resotherm(c);
    EXPECT_NE(guessed.status, 0) << c << "\n" << guessed.err;  // '|' is not detected: a column is missing
    const RunResult forced = run_resotherm(c + " --delimiter '|'");
    EXPECT_EQ(forced.status, 0) << c << "\n" << forced.err;
  }
}

TEST(DelimiterOption, ABadDelimiterIsBadUsageOnEveryCommand) {
  const PipeFiles f = write_pipe_files();
  const std::string previous = "previous contents, must survive\n";
  for (const std::string& c : commands(f)) {
    for (const char* bad : {"x", "';;'", "'\"'", "'ab'"}) {
      write_file(f.dir / "out.json", previous);
      write_file(f.dir / "comp.csv", previous);
      write_file(f.dir / "sim.csv", previous);
      const RunResult r = run_resotherm(c + " --delimiter " + bad);
      EXPECT_EQ(r.status, 2) << c << " --delimiter " << bad << "\n" << r.err;
      EXPECT_NE(r.err.find("--delimiter"), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
      EXPECT_EQ(read_file(f.dir / "out.json"), previous);
      EXPECT_EQ(read_file(f.dir / "comp.csv"), previous);
      EXPECT_EQ(read_file(f.dir / "sim.csv"), previous);
    }
  }
  EXPECT_FALSE(fs::exists(f.dir / "report"));
}
