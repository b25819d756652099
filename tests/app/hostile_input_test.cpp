// Hostile input to the commands: nothing lost, nothing crashes.
// Every refusal is one line on stderr and a non-zero exit (1 bad data, 2 bad
// usage), and a file already at the output stays as it was.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <string>

#include "support/cli.hpp"
#include "support/gyro_generator.hpp"

namespace resotherm::test {
namespace {

const std::string previous = "previous contents, must survive\n";
const std::string model_text =
    R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47},
        "bias": {"coefficients": [1469.5, -36.92, -0.25]}})";

std::string valid_log() {
  GyroTruth g;
  const Staircase chamber{{0, 20, 40}, 3600.0, 1.0};
  return gyro_csv(simulate_gyro(g, chamber, chamber.duration_s(), 0.2, 11));
}


// Runs a shell command line with RESOTHERM for the binary; the exit status
// (-1 if killed by a signal).
int shell(const std::string& line) {
  const std::string cmd = "RESOTHERM='" + std::string(RESOTHERM_EXE) + "'; " + line;
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

void expect_one_line_failure(const RunResult& r, int status, const std::string& expect) {
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << "message: " << r.err;
}

TEST(HostileOutputs, CalibrateRefusesToWriteItsInput) {
  const auto dir = scratch_dir();
  const std::string log = valid_log();
  write_file(dir / "in.csv", log);
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "in.csv") + " --out " + q(dir / "in.csv"));
  expect_one_line_failure(r, 1, "is the input");
  EXPECT_EQ(read_file(dir / "in.csv"), log);
}

TEST(HostileOutputs, CompensateRefusesToWriteItsModelOrInput) {
  const auto dir = scratch_dir();
  write_file(dir / "model.json", model_text);
  write_file(dir / "in.csv", valid_log());
  for (const char* target : {"model.json", "in.csv"}) {
    const RunResult r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                                      " --out " + q(dir / target));
    expect_one_line_failure(r, 1, "is the input");
  }
  EXPECT_EQ(read_file(dir / "model.json"), model_text);
  // The input as stdin, redirected from the output.
  const std::string log = read_file(dir / "in.csv");
  const int status = shell("\"$RESOTHERM\" compensate --model " + q(dir / "model.json") + " --input - --out " +
                           q(dir / "in.csv") + " < " + q(dir / "in.csv") + " 2>/dev/null");
  EXPECT_EQ(status, 1);
  EXPECT_EQ(read_file(dir / "in.csv"), log);
}

TEST(HostileOutputs, JsonOnAFullDiskIsAnError) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  EXPECT_EQ(shell("\"$RESOTHERM\" adev --input " + q(dir / "in.csv") + " --col rate_dph --json >/dev/full 2>/dev/null"), 1);
  EXPECT_EQ(shell("\"$RESOTHERM\" stability --input " + q(dir / "in.csv") + " --col rate_dph --json >/dev/full 2>/dev/null"),
            1);
  write_file(dir / "model.json", model_text);
  EXPECT_EQ(shell("\"$RESOTHERM\" compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                  " --out - >/dev/full 2>/dev/null"),
            1);
  EXPECT_EQ(shell("\"$RESOTHERM\" compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                  " --out /dev/full 2>/dev/null"),
            1);
}

TEST(HostileOutputs, DevStdoutIsWrittenNotReplaced) {
  const auto dir = scratch_dir();
  write_file(dir / "model.json", model_text);
  write_file(dir / "in.csv", valid_log());
  const RunResult r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                                    " --out /dev/stdout");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("time_s,", 0), 0u);
  struct stat st {};
  ASSERT_EQ(::lstat("/dev/stdout", &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
}

TEST(HostileNumbers, CompensateRefusesANonFiniteResult) {
  const auto dir = scratch_dir();
  std::string log = valid_log();
  // Line 7's frequency cell becomes 1e300: T̂ and q(T̂) overflow.
  std::size_t begin = 0;
  for (int i = 1; i < 7; ++i) begin = log.find('\n', begin) + 1;
  std::size_t a = log.find(',', log.find(',', begin) + 1) + 1;
  log.replace(a, log.find(',', a) - a, "1e300");
  write_file(dir / "in.csv", log);
  write_file(dir / "model.json", model_text);
  write_file(dir / "out.csv", previous);
  const RunResult r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                                    " --out " + q(dir / "out.csv"));
  expect_one_line_failure(r, 1, ":7:");
  EXPECT_NE(r.err.find("not finite"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "out.csv"), previous);
}

TEST(HostileNumbers, CalibrateRefusesAFrequencyThatOverflows) {
  const auto dir = scratch_dir();
  std::string log = valid_log();
  std::size_t begin = 0;
  for (int i = 1; i < 9; ++i) begin = log.find('\n', begin) + 1;
  std::size_t a = log.find(',', log.find(',', begin) + 1) + 1;
  log.replace(a, log.find(',', a) - a, "1e300");
  write_file(dir / "in.csv", log);
  write_file(dir / "model.json", previous);
  const RunResult r = run_resotherm("calibrate --input " + q(dir / "in.csv") + " --out " + q(dir / "model.json"));
  expect_one_line_failure(r, 1, ":9:");
  EXPECT_EQ(read_file(dir / "model.json"), previous);
}

TEST(HostileNumbers, AModelWhoseResultsOverflowIsRefused) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  write_file(dir / "out.csv", previous);
  for (const std::string& m : {
           std::string(R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 1e-300, "f0_hz": 3837.47},
               "bias": {"coefficients": [1, 1, 1]}, "range": {"freq_min_hz": 3836, "freq_max_hz": 3840}})"),
           std::string(R"({"format": "resotherm-model", "version": 1, "thermometer": {"k_hz_per_c": 0.05, "f0_hz": 3837.47},
               "bias": {"coefficients": [1, 1e308, 1e308]}, "range": {"freq_min_hz": 3836, "freq_max_hz": 3840}})")}) {
    write_file(dir / "model.json", m);
    const RunResult r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                                      " --out " + q(dir / "out.csv"));
    expect_one_line_failure(r, 1, "not be finite");
    EXPECT_EQ(read_file(dir / "out.csv"), previous);
  }
}

TEST(HostileNumbers, AHugeModelVersionIsNotTruncated) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  write_file(dir / "model.json",  // 2^32 + 1: get<int>() made it 1
             R"({"format": "resotherm-model", "version": 4294967297, "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47},
                 "bias": {"coefficients": [1469.5]}})");
  const RunResult r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                                    " --out " + q(dir / "out.csv"));
  expect_one_line_failure(r, 1, "newer");
}

TEST(HostileOptions, StabilityWithAHugeTauFailsCleanly) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  for (const char* tau : {"1e300", "1e19", "1e308"}) {
    const RunResult r = run_resotherm("stability --input " + q(dir / "in.csv") + " --col rate_dph --tau " + tau);
    expect_one_line_failure(r, 1, "2 windows");
  }
  const RunResult nan = run_resotherm("stability --input " + q(dir / "in.csv") + " --col rate_dph --tau nan");
  EXPECT_EQ(nan.status, 2) << nan.err;
}

TEST(HostileOptions, SimulateRefusesNonFiniteOverrides) {
  const auto dir = scratch_dir();
  for (const std::string opt : {"--duration nan", "--duration inf", "--rate-hz nan", "--rate-hz inf",
                                "--duration 1e300", "--rate-hz 1e300"}) {
    const RunResult r =
        run_resotherm("simulate --scenario paper-static --out " + q(dir / "out.csv") + " " + opt);
    EXPECT_EQ(r.status, 2) << opt << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv")) << opt;
  }
}

// CLI11 alone read "0x10" as 16 and "0x0.8" as 0.5: every floating-point
// option now takes decimal numbers only, as the CSV cells do.
TEST(HostileOptions, FloatingPointOptionsAreDecimal) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  const std::string adev = "adev --input " + q(dir / "in.csv") + " --col rate_dph ";
  for (const std::string cmd : {adev + "--rate-hz 0x10", adev + "--confidence 0x0.8", adev + "--rate-hz ' 1e1x'",
                                "stability --input " + q(dir / "in.csv") + " --col rate_dph --tau 0x1p3",
                                "simulate --scenario paper-static --duration 0x10 --out " + q(dir / "out.csv")}) {
    const RunResult r = run_resotherm(cmd);
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("must be a finite decimal number"), std::string::npos) << cmd << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << cmd;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out.csv"));
  EXPECT_EQ(run_resotherm(adev + "--rate-hz 1e1 --taus 1").status, 0);
  EXPECT_EQ(run_resotherm(adev + "--rate-hz '+1e1 ' --taus 1").status, 0);  // blanks as around a CSV cell
}

// Integers likewise: CLI11 alone read --seed 010 as 8 and 0x10 as 16,
// clamped 2^64 to 2^64 − 1, and wrapped --lot-outlier -1.
TEST(HostileOptions, IntegerOptionsAreDecimal) {
  const auto dir = scratch_dir();
  const std::string simulate = "simulate --scenario paper-static --duration 1 --out " + q(dir / "s.csv");
  for (const std::string bad : {" --seed 0x10", " --seed 18446744073709551616", " --seed -1", " --seed 1e3",
                                " --lot 2 --lot-outlier -1"}) {
    const RunResult r = run_resotherm(simulate + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("decimal integer"), std::string::npos) << bad << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "s.csv"));
  // Leading zeros are decimal: seed 010 is seed 10.
  ASSERT_EQ(run_resotherm(simulate + " --seed 010").status, 0);
  const std::string ten = read_file(dir / "s.csv");
  ASSERT_EQ(run_resotherm(simulate + " --seed 10").status, 0);
  EXPECT_EQ(read_file(dir / "s.csv"), ten);
  ASSERT_EQ(run_resotherm(simulate + " --seed 8").status, 0);
  EXPECT_NE(read_file(dir / "s.csv"), ten);
}

TEST(HostileOptions, OutColNamesAreValidated) {
  const auto dir = scratch_dir();
  write_file(dir / "model.json", model_text);
  write_file(dir / "in.csv", valid_log());
  for (const std::string name : {"'a,b'", "'a\"b'", "\"$(printf 'a\\nb')\"", "''", "rate_dph"}) {
    const RunResult r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " +
                                      q(dir / "in.csv") + " --out " + q(dir / "out.csv") + " --out-col " + name);
    EXPECT_NE(r.status, 0) << name;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv")) << name;
  }
}

TEST(HostileFiles, ANonUtf8FileNameIsCarriedThrough) {
  const auto dir = scratch_dir();
  const std::filesystem::path in = dir / "chamber\xff\xfe.csv";
  write_file(in, valid_log());
  const RunResult r = run_resotherm("calibrate --input " + q(in) + " --out " + q(dir / "model.json"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "model.json"));
  const RunResult j = run_resotherm("adev --input " + q(in) + " --col rate_dph --json");
  EXPECT_EQ(j.status, 0) << j.err;
  EXPECT_NE(j.out.find("chamber\xef\xbf\xbd"), std::string::npos);  // U+FFFD
}

TEST(HostileFiles, AFifoGivenByPathIsReadOnce) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  const RunResult file = run_resotherm("adev --input " + q(dir / "in.csv") + " --col rate_dph --json");
  ASSERT_EQ(file.status, 0) << file.err;
  const std::string fifo = q(dir / "pipe");
  const std::string out = q(dir / "fifo.out");
  const int status = shell("mkfifo " + fifo + " && (cat " + q(dir / "in.csv") + " > " + fifo + " &) && \"$RESOTHERM\" adev --input " +
                           fifo + " --col rate_dph --json > " + out + " 2>" + q(dir / "fifo.err"));
  EXPECT_EQ(status, 0) << read_file(dir / "fifo.err");
  // Same numbers; only the input's name differs.
  std::string got = read_file(dir / "fifo.out");
  std::string want = file.out;
  const auto strip = [](std::string s, const std::string& name) {
    for (std::size_t p; (p = s.find(name)) != std::string::npos;) s.erase(p, name.size());
    return s;
  };
  EXPECT_EQ(strip(got, (dir / "pipe").string()), strip(want, (dir / "in.csv").string()));
}

// An error found after reading (here a time step) names its cell by reading
// the file again, with the --delimiter given; a pipe is not read again (it
// gave "empty file", and a FIFO hung): its line only.
TEST(HostileFiles, ACellFoundWrongAfterReadingIsFoundAgainOnlyInARegularFile) {
  const auto dir = scratch_dir();
  write_file(dir / "bars.csv", "time_s|rate\n0|1\n1|2\n2|3\n2.5|4\n4|5\n");
  expect_one_line_failure(run_resotherm("adev --input " + q(dir / "bars.csv") + " --col rate --delimiter '|'"), 1,
                          "bars.csv:5:1: column 'time_s': time step 0.5 s");
  write_file(dir / "gap.csv", "time_s,rate\n0,1\n1,2\n2,3\n2.5,4\n4,5\n");
  const std::string fifo = q(dir / "pipe");
  const int status = shell("mkfifo " + fifo + " && (cat " + q(dir / "gap.csv") + " > " + fifo +
                           " &) && timeout 60 \"$RESOTHERM\" adev --input " + fifo + " --col rate 2>" +
                           q(dir / "fifo.err"));
  EXPECT_EQ(status, 1);
  EXPECT_NE(read_file(dir / "fifo.err").find("pipe:5: column 'time_s': time step 0.5 s"), std::string::npos)
      << read_file(dir / "fifo.err");
}

TEST(HostileNumbers, AdevRefusesAConstantRecordUpFront) {
  const auto dir = scratch_dir();
  std::string csv = "time_s,rate_dph\n";
  for (int i = 0; i < 1000; ++i) csv += std::to_string(i) + ",5\n";
  write_file(dir / "in.csv", csv);
  const RunResult r = run_resotherm("adev --input " + q(dir / "in.csv") + " --col rate_dph --json");
  expect_one_line_failure(r, 1, "constant");
  EXPECT_TRUE(r.out.empty());
}

TEST(HostileNumbers, AdevAndStabilityRefuseRatesWhoseSquaresOverflow) {
  const auto dir = scratch_dir();
  std::string csv = "time_s,rate_dph\n";
  for (int i = 0; i < 1000; ++i) csv += std::to_string(i) + "," + (i == 500 ? "1e300" : std::to_string(i % 7)) + "\n";
  write_file(dir / "in.csv", csv);
  for (const char* cmd : {"adev", "stability"}) {
    const RunResult r = run_resotherm(std::string(cmd) + " --input " + q(dir / "in.csv") + " --col rate_dph --json");
    expect_one_line_failure(r, 1, ":502:5: column 'rate_dph'");  // "500,1e300": the cell at 5
    EXPECT_TRUE(r.out.empty());
  }
}

// At the other end: values all below 1e-150 have squares that underflow,
// and adev gave 0.000000e+00 with exit 0.
TEST(HostileNumbers, AdevRefusesRatesWhoseSquaresUnderflow) {
  const auto dir = scratch_dir();
  std::string csv = "time_s,rate_dph\n";
  for (int i = 0; i < 1000; ++i) csv += std::to_string(i) + "," + std::to_string(i % 7 + 1) + "e-170\n";
  write_file(dir / "in.csv", csv);
  const RunResult r = run_resotherm("adev --input " + q(dir / "in.csv") + " --col rate_dph --taus 1,10 --json");
  expect_one_line_failure(r, 1, "in.csv: column 'rate_dph': every value is below 1e-150 in size");
  EXPECT_TRUE(r.out.empty());
}

TEST(HostileCsv, CompensateReadsASpreadsheetsCsvAndWritesPlainCsv) {
  const auto dir = scratch_dir();
  write_file(dir / "model.json", model_text);
  // Excel, German locale: BOM, sep= line, semicolons, decimal commas, CRLF.
  write_file(dir / "in.csv",
             "\xEF\xBB\xBFsep=;\r\ntime_s;freq_hz;rate_dph;\"note\"\r\n0;3837,47;1469,5;\"a;b\"\r\n1;3837,5;1469;x\r\n");
  const RunResult r = run_resotherm("compensate --model " + q(dir / "model.json") + " --input " + q(dir / "in.csv") +
                                    " --out " + q(dir / "out.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string out = read_file(dir / "out.csv");
  EXPECT_EQ(out.substr(0, out.find('\n')), "time_s,freq_hz,rate_dph,note,rate_comp");
  EXPECT_NE(out.find("\n0,3837.47,1469.5,a;b,0\n"), std::string::npos) << out;
}

TEST(HostileCsv, AdevReadsSemicolonsAndDecimalCommasLikePlainCsv) {
  const auto dir = scratch_dir();
  std::string plain = "time_s,rate_dph\n", excel = "\xEF\xBB\xBFtime_s;rate_dph\r\n", tabbed = "time_s\trate_dph\n";
  for (int i = 0; i < 2000; ++i) {
    const std::string v = std::to_string((i * 7919) % 113) + ".25";
    plain += std::to_string(i) + "," + v + "\n";
    excel += std::to_string(i) + ";" + v.substr(0, v.find('.')) + ",25\r\n";
    tabbed += std::to_string(i) + "\t" + v + "\n";
  }
  write_file(dir / "plain.csv", plain);
  write_file(dir / "excel.csv", excel);
  write_file(dir / "tabbed.csv", tabbed);
  const RunResult a = run_resotherm("adev --input " + q(dir / "plain.csv") + " --col rate_dph");
  const RunResult b = run_resotherm("adev --input " + q(dir / "excel.csv") + " --col rate_dph");
  const RunResult c = run_resotherm("adev --input " + q(dir / "tabbed.csv") + " --col rate_dph --delimiter tab");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  ASSERT_EQ(c.status, 0) << c.err;
  const auto table = [](const std::string& s) { return s.substr(s.find('\n')); };  // after the line naming the file
  EXPECT_EQ(table(a.out), table(b.out));
  EXPECT_EQ(table(a.out), table(c.out));
}

TEST(HostileFiles, CalibrateWithAReportReadsAFifoOnce) {
  const auto dir = scratch_dir();
  write_file(dir / "in.csv", valid_log());
  const std::string fifo = q(dir / "pipe");
  // Before, the report opened the FIFO a second time and waited for a
  // writer for ever (timeout: status 124).
  const int status = shell("mkfifo " + fifo + " && (cat " + q(dir / "in.csv") + " > " + fifo +
                           " &) && timeout 120 \"$RESOTHERM\" calibrate --input " + fifo + " --out " +
                           q(dir / "model.json") + " --report " + q(dir / "report") + " >/dev/null 2>" + q(dir / "err"));
  EXPECT_EQ(status, 0) << read_file(dir / "err");
  EXPECT_TRUE(std::filesystem::exists(dir / "model.json"));
}

// Every numeric option of every command given hostile values: never a
// signal, always 0, 1 or 2, and a message when not 0 (found: --tau 1e300
// died of SIGFPE, --duration nan was ignored).
TEST(HostileOptions, NoOptionValueCrashesACommand) {
  const auto dir = scratch_dir();
  std::string csv = "time_s,rate_dph,freq_hz\n";
  for (int i = 0; i < 400; ++i) csv += std::to_string(i) + "," + std::to_string((i * 37) % 11) + ",3837.5\n";
  write_file(dir / "in.csv", csv);
  write_file(dir / "model.json", model_text);
  const std::string in = q(dir / "in.csv");
  const std::vector<std::string> commands = {
      "stability --input " + in + " --col rate_dph --tau ",
      "stability --input " + in + " --col rate_dph --rate-hz ",
      "adev --input " + in + " --col rate_dph --confidence ",
      "adev --input " + in + " --col rate_dph --rate-hz ",
      "adev --input " + in + " --col rate_dph --taus ",
      "simulate --scenario paper-static --out " + q(dir / "sim.csv") + " --duration ",
      "simulate --scenario paper-static --out " + q(dir / "sim.csv") + " --rate-hz ",
      "simulate --scenario paper-static --out " + q(dir / "sim.csv") + " --duration 10 --seed ",
      "fit --input " + in + " --x time_s --y rate_dph --order ",
      "calibrate --input " + in + " --out " + q(dir / "m.json") + " --window-s ",
      "calibrate --input " + in + " --out " + q(dir / "m.json") + " --bias-order ",
  };
  const std::vector<std::string> values = {"nan", "inf", "-inf", "-1", "0", "1e308", "1e-308", "''", "abc",
                                           "18446744073709551616", "-0", "1e300"};
  for (const auto& c : commands)
    for (const auto& v : values) {
      const RunResult r = run_resotherm(c + v);
      EXPECT_TRUE(r.status == 0 || r.status == 1 || r.status == 2) << c << v << ": status " << r.status << " " << r.err;
      if (r.status != 0) {
        EXPECT_FALSE(r.err.empty()) << c << v;
      }
      if (r.status == 1) {
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << c << v << ": " << r.err;
      }
      std::filesystem::remove(dir / "sim.csv");
    }
}

}  // namespace
}  // namespace resotherm::test
