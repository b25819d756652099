// The exit statuses of the command-line contract, one row per kind of error
// (docs/architecture.md, "Error policy"): CLI11 parse errors and
// RequestErrors (UsageError and UnknownSampleInterval among them) exit 2
// with "resotherm: <message>"; DataErrors, whether io's or an analysis',
// exit 1 with "resotherm: error: <message>". The messages are
// compared whole: they are part of the contract.
#include <gtest/gtest.h>

#include <string>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

struct ExitCase {
  const char* kind;
  std::string args;  // after `resotherm`, in the scratch folder
  int status;
  std::string err;   // stderr, whole
};

TEST(ExitStatus, EachKindOfErrorHasItsStatusAndOneLine) {
  const auto dir = scratch_dir();
  write_file(dir / "bad.csv", "time_s,rate\n0,1\n1,2\n2,x\n3,4\n");
  write_file(dir / "notime.csv", "rate\n1\n2\n3\n4\n");
  write_file(dir / "short.csv", "time_s,rate\n0,1\n1,2\n2,3\n3,4\n4,5\n");
  const std::string d = dir.string() + "/";
  const ExitCase cases[] = {
      {"parse error", "stability --input " + d + "short.csv --col rate --bogus", 2,
       "resotherm: The following argument was not expected: --bogus (see --help)\n"},
      {"UsageError", "adev --input " + d + "short.csv --col rate --window 5", 2,
       "resotherm: --window and --step go with --dynamic\n"},
      {"RequestError (workflow)", "calibrate --input " + d + "short.csv --rate-col rate,rate --out " + d + "m.json", 2,
       "resotherm: --rate-col: column 'rate' named twice\n"},
      {"UnknownSampleInterval", "stability --input " + d + "notime.csv --col rate", 2,
       "resotherm: " + d +
           "notime.csv has no column 'time_s': the sample interval is unknown: give --time-col C (a time column in s) "
           "or --rate-hz R\n"},
      {"DataError (io: a bad cell)", "stability --input " + d + "bad.csv --col rate", 1,
       "resotherm: error: " + d + "bad.csv:4:3: column 'rate': 'x' is not a number\n"},
      {"DataError (analysis: too short for tau)", "stability --input " + d + "short.csv --col rate --tau 100", 1,
       "resotherm: error: " + d +
           "short.csv: column 'rate': bias stability at tau = 100 s needs at least 2 windows; the record has 5 "
           "samples at tau0 = 1 s\n"},
      {"DataError (analysis: tau beyond the record)", "adev --input " + d + "short.csv --col rate --taus 100", 1,
       "resotherm: error: " + d + "short.csv: tau 100.000000 s needs more than the 5 samples there are for oadev\n"},
  };
  for (const ExitCase& c : cases) {
    const RunResult r = run_resotherm(c.args);
    EXPECT_EQ(r.status, c.status) << c.kind << ": " << r.err;
    EXPECT_EQ(r.err, c.err) << c.kind;
  }
}

}  // namespace
}  // namespace resotherm::test
