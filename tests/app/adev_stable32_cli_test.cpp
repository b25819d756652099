// `resotherm adev` with the Hadamard, parabolic and time-error statistics (hdev non-overlapping,
// ohdev, pdev, mtie, tierms) and --kind rate|angle, end to end against
// Stable32's tables: the same phase record as a column of angles (phase)
// and as a column of rates (its differences) gives the printed values,
// n_terms exact, and the same numbers either way.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/stable32_reference.hpp"
#include "support/cli.hpp"

namespace resotherm::test {
namespace {

std::string column_csv(const std::filesystem::path& path, const std::vector<double>& v) {
  std::string text = "v\n";
  for (double x : v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g\n", x);
    text += buf;
  }
  write_file(path, text);
  return path.string();
}

std::string tau_list(const std::vector<Stable32Row>& rows) {
  std::string s;
  for (const auto& r : rows) s += (s.empty() ? "" : ",") + std::to_string(r.m);
  return s;
}

nlohmann::json adev_json(const std::string& csv, const std::string& args) {
  const auto r = run_resotherm("adev --input " + csv + " --col v --rate-hz 1 --json " + args);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

struct Table {
  const char* set;
  const char* stat;
  const char* file;  // under allan-reference/
  bool tie;          // 4-column MTIE / TIE rms table
};

const Table tables[] = {
    {"phasedat", "adev", "phasedat/phase_dat_adev_octave.txt", false},
    {"phasedat", "oadev", "phasedat/phase_dat_oadev_octave.txt", false},
    {"phasedat", "mdev", "phasedat/phase_dat_mdev_octave.txt", false},
    {"phasedat", "tdev", "phasedat/phase_dat_tdev_octave.txt", false},
    {"phasedat", "hdev", "phasedat/phase_dat_hdev_octave.txt", false},
    {"phasedat", "ohdev", "phasedat/phase_dat_ohdev_octave.txt", false},
    {"phasedat", "mtie", "phasedat/phase_dat_mtie.txt", true},
    {"phasedat", "tierms", "phasedat/phase_dat_tierms.txt", true},
    {"tic", "hdev", "tic/tic_hdev.txt", false},
    {"tic", "ohdev", "tic/tic_ohdev.txt", false},
    {"tic", "tierms", "tic/tic_tierms.txt", true},
};

TEST(AdevStable32Cli, AngleAndRateColumnsGiveStable32sTablesAndTheSameNumbers) {
  const auto dir = scratch_dir();
  std::map<std::string, std::pair<std::string, std::string>> csv;  // set -> (angle, rate)
  for (const char* set : {"phasedat", "tic"}) {
    const auto x = reference_phase(set);
    ASSERT_GT(x.size(), 1000u);
    csv[set] = {column_csv(dir / (std::string(set) + "_angle.csv"), x),
                column_csv(dir / (std::string(set) + "_rate.csv"), differences(x))};
  }
  for (const Table& t : tables) {
    SCOPED_TRACE(t.file);
    const auto path = shared_data("allan-reference/") + t.file;
    const auto rows = t.tie ? read_stable32_tie(path) : read_stable32(path);
    ASSERT_FALSE(rows.empty());
    const std::string args = std::string("--stat ") + t.stat + " --taus " + tau_list(rows);
    const auto angle = adev_json(csv[t.set].first, args + " --kind angle");
    const auto rate = adev_json(csv[t.set].second, args);
    ASSERT_EQ(angle["m"].size(), rows.size());
    ASSERT_EQ(rate["m"].size(), rows.size());
    EXPECT_EQ(angle["stat"], t.stat);
    EXPECT_EQ(angle["kind"], "angle");
    EXPECT_EQ(rate["kind"], "rate");
    EXPECT_EQ(angle["n_samples"], rate["n_samples"]);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      SCOPED_TRACE("m = " + std::to_string(rows[i].m));
      const double a = angle["deviation"][i].get<double>(), r = rate["deviation"][i].get<double>();
      EXPECT_NEAR(a, rows[i].sigma, rows[i].sigma_half_unit + 1e-7 * rows[i].sigma);
      EXPECT_NEAR(r, rows[i].sigma, rows[i].sigma_half_unit + 1e-7 * rows[i].sigma);
      EXPECT_NEAR(a, r, 1e-12 * r);
      EXPECT_EQ(angle["n_terms"][i].get<std::size_t>(), rows[i].n_terms);
      EXPECT_EQ(rate["n_terms"][i].get<std::size_t>(), rows[i].n_terms);
      EXPECT_EQ(angle["alpha"][i], rate["alpha"][i]);
    }
  }
}

TEST(AdevStable32Cli, PdevFromAnglesAndRatesAgreeAndHasNoEdf) {
  const auto dir = scratch_dir();
  const auto x = reference_phase("phasedat");
  const auto angle = adev_json(column_csv(dir / "a.csv", x), "--stat pdev --kind angle");
  const auto rate = adev_json(column_csv(dir / "r.csv", differences(x)), "--stat pdev");
  ASSERT_EQ(angle["deviation"].size(), rate["deviation"].size());
  ASSERT_GE(rate["deviation"].size(), 8u);
  for (std::size_t i = 0; i < rate["deviation"].size(); ++i) {
    const double r = rate["deviation"][i].get<double>();
    EXPECT_NEAR(angle["deviation"][i].get<double>(), r, 1e-12 * r);
    EXPECT_TRUE(rate["edf"][i].is_null());  // no edf is known for pdev: null, not a made-up interval
    EXPECT_TRUE(rate["ci_low"][i].is_null());
  }
  // m = 1: the Allan deviation (NBS table: 2.922319e-01).
  EXPECT_NEAR(rate["deviation"][0].get<double>(), 2.922319e-01, 0.5e-7);
  // The table says so with a dash, not a printed NaN.
  const auto text = run_resotherm("adev --input " + (dir / "r.csv").string() + " --col v --rate-hz 1 --stat pdev");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(text.out.find("nan"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("(no edf for pdev: -)"), std::string::npos) << text.out;
}

TEST(AdevStable32Cli, UnitsOfAnAngleColumnAndTheHdevNote) {
  const auto dir = scratch_dir();
  const auto x = reference_phase("phasedat");
  const auto csv = column_csv(dir / "deg.csv", x);
  const auto oadev = adev_json(csv, "--kind angle --unit deg");
  EXPECT_EQ(oadev["units"]["deviation"], "deg/s");
  const auto mtie = adev_json(csv, "--kind angle --unit deg --stat mtie");
  EXPECT_EQ(mtie["units"]["deviation"], "deg");
  const auto rate_mtie = adev_json(column_csv(dir / "dps.csv", differences(x)), "--unit dps --stat tierms");
  EXPECT_EQ(rate_mtie["units"]["deviation"], "dps·s");

  const auto h = run_resotherm("adev --input " + csv + " --col v --rate-hz 1 --kind angle --stat hdev");
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_NE(h.out.find("Hadamard deviation (non-overlapping) (hdev) of angle column"), std::string::npos) << h.out;
  EXPECT_NE(h.err.find("note: hdev is the non-overlapping Hadamard deviation"), std::string::npos) << h.err;
  EXPECT_NE(h.err.find("--stat ohdev"), std::string::npos);
  const auto h_bad = run_resotherm("adev --input " + csv + " --col nope --rate-hz 1 --stat hdev");
  EXPECT_EQ(h_bad.status, 1);
  EXPECT_EQ(h_bad.err.find("note:"), std::string::npos) << "an error is one line: " << h_bad.err;

  const auto bad = run_resotherm("adev --input " + csv + " --col v --rate-hz 1 --kind phase");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--kind must be rate or angle"), std::string::npos) << bad.err;
  const auto stat = run_resotherm("adev --input " + csv + " --col v --rate-hz 1 --stat theo9");
  EXPECT_EQ(stat.status, 2);
  EXPECT_NE(stat.err.find("ohdev, pdev, mtie, tierms, totdev, mtotdev, ttotdev, htotdev, theo1 or gradev"), std::string::npos) << stat.err;
}

}  // namespace
}  // namespace resotherm::test
