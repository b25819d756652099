// `resotherm adev` and `resotherm stability` end to end (docs/cli-contract.md).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/stable32_reference.hpp"
#include "support/cli.hpp"

namespace resotherm::test {
namespace {

// PHASE.DAT as a CSV of fractional frequency with a 0.5 s time column.
std::string phase_dat_csv(const std::filesystem::path& dir) {
  const auto y = phase_dat_frequency();
  std::string text = "# PHASE.DAT differences\ntime_s,y\n";
  for (std::size_t i = 0; i < y.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f,%.17g\n", 0.5 * static_cast<double>(i), y[i]);
    text += buf;
  }
  const auto path = dir / "phase.csv";
  write_file(path, text);
  return path.string();
}

std::string fmt_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

TEST(AdevCli, JsonHasTheContractKeysAndStable32sNumbers) {
  const auto dir = scratch_dir();
  const auto csv = phase_dat_csv(dir);
  const auto r = run_resotherm("adev --input " + csv + " --col y --time-col time_s --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto rows = read_stable32(shared_data("allan-reference/phasedat/phase_dat_oadev_octave.txt"));
  ASSERT_EQ(j["tau_s"].size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_DOUBLE_EQ(j["tau_s"][i].get<double>(), 0.5 * static_cast<double>(rows[i].m));
    EXPECT_EQ(j["m"][i].get<std::size_t>(), rows[i].m);
    EXPECT_EQ(j["n_terms"][i].get<std::size_t>(), rows[i].n_terms);
    EXPECT_NEAR(j["adev"][i].get<double>(), rows[i].sigma, rows[i].sigma_half_unit + 1e-7 * rows[i].sigma);
  }
  EXPECT_EQ(j["stat"], "oadev");
  EXPECT_EQ(j["deviation"], j["adev"]);
  EXPECT_DOUBLE_EQ(j["tau0_s"].get<double>(), 0.5);
}

TEST(AdevCli, StatAndTauListAndReadableTable) {
  const auto dir = scratch_dir();
  const auto csv = phase_dat_csv(dir);
  const auto r = run_resotherm("adev --input " + csv + " --col y --rate-hz 1 --stat mdev --taus 1,10,100 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stat"], "mdev");
  // NIST SP 1065's NBS table (PHASE.DAT is the same data, shifted): MDEV at τ = 10 s.
  EXPECT_NEAR(j["mdev"][1].get<double>(), 6.172376e-02, 0.5e-8);
  const auto t = run_resotherm("adev --input " + csv + " --col y --stat ohdev");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("overlapping Hadamard deviation"), std::string::npos);
  EXPECT_EQ(t.err, "");
  EXPECT_NE(t.out.find("tau0 = 0.5 s (from time column 'time_s')"), std::string::npos) << t.out;
}

TEST(AdevCli, RefusesAGappedTimeColumnNamingTheLine) {
  const auto dir = scratch_dir();
  write_file(dir / "gap.csv", "time_s,rate_dph\n0,1\n1,2\n2,3\n4,4\n5,5\n");
  const auto r = run_resotherm("adev --input " + (dir / "gap.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("gap.csv:5:1: column 'time_s': time step 2 s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("irregular or gapped"), std::string::npos) << r.err;
  // Backwards or repeated times are said to be so (not compared with a
  // median step of -1 s or 0 s).
  write_file(dir / "back.csv", "time_s,rate_dph\n3,1\n2,2\n1,3\n0,4\n");
  const auto back = run_resotherm("adev --input " + (dir / "back.csv").string());
  EXPECT_EQ(back.status, 1);
  EXPECT_NE(back.err.find("back.csv:3:1: column 'time_s': time does not increase (step -1 s"), std::string::npos)
      << back.err;
  // A sample rate whose τ would overflow.
  const auto slow = run_resotherm("adev --input " + (dir / "gap.csv").string() + " --col rate_dph --rate-hz 1e-308");
  EXPECT_EQ(slow.status, 2);
  EXPECT_NE(slow.err.find("the sample rate must be between 1e-9 and 1e12 Hz"), std::string::npos) << slow.err;
}

// Jitter of about ±0.5 % around the median step is accepted (every step
// within 1 % of the median), a single step 1.6 % off is refused: from a file
// (whose time column is first only summarised) and from stdin (stored) alike.
// Steps are multiples of 2^-10 s so the times, and the step named, are exact.
TEST(AdevCli, AcceptsJitterWithinOnePercentAndRefusesMore) {
  const auto dir = scratch_dir();
  auto csv = [](double odd_step) {
    const double steps[] = {1019.0 / 1024, 1.0, 1029.0 / 1024, 1.0};
    std::string text = "time_s,rate_dph\n";
    double t = 0;
    for (int i = 0; i < 64; ++i) {
      text += fmt_time(t) + "," + std::to_string(i % 5) + "\n";
      t += i == 40 ? odd_step : steps[i % 4];
    }
    return text;
  };
  write_file(dir / "jitter.csv", csv(1.0));
  const auto ok = run_resotherm("adev --input " + (dir / "jitter.csv").string() + " --json");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_NEAR(nlohmann::json::parse(ok.out)["tau0_s"].get<double>(), 1.0, 1e-3);
  EXPECT_EQ(run_resotherm("adev --input - --json", csv(1.0)).status, 0);

  write_file(dir / "odd.csv", csv(1040.0 / 1024));
  const auto from_file = run_resotherm("adev --input " + (dir / "odd.csv").string());
  const auto from_stdin = run_resotherm("adev --input -", csv(1040.0 / 1024));
  // (Streamed input is read once: its line, not its column.)
  for (const auto& [r, where] :
       {std::pair{from_file, (dir / "odd.csv").string() + ":43:1"}, std::pair{from_stdin, std::string("<stdin>:43")}}) {
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(where + ": column 'time_s': time step 1.015625 s"), std::string::npos) << r.err;
  }
}

TEST(AdevCli, AsksForTheSampleIntervalWhenThereIsNoTimeColumn) {
  const auto dir = scratch_dir();
  write_file(dir / "r.csv", "rate_dph\n1\n2\n3\n4\n5\n6\n7\n8\n");
  const auto r = run_resotherm("adev --input " + (dir / "r.csv").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--time-col"), std::string::npos) << r.err;
  EXPECT_EQ(run_resotherm("adev --input " + (dir / "r.csv").string() + " --rate-hz 10").status, 0);
  const auto bad = run_resotherm("adev --input " + (dir / "r.csv").string() + " --rate-hz 10 --taus fortnightly");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err.find("--time-col"), std::string::npos) << bad.err;  // the advice is for the missing interval only
}

TEST(AdevCli, ABadCellNamesFileLineAndColumn) {
  const auto dir = scratch_dir();
  write_file(dir / "b.csv", "time_s,rate_dph\n0,1\n1,x\n2,3\n");
  const auto r = run_resotherm("adev --input " + (dir / "b.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("b.csv:3:3: column 'rate_dph': 'x' is not a number"), std::string::npos) << r.err;
}

TEST(AdevCli, AnOffGridTauIsRoundedToTheNearestFactorWithANote) {
  // As allantools: τ = 2.4 s at τ0 = 0.5 s is m = 5 (2.5 s), said on stderr
  // (--json) or under the table, and in the JSON's rounded_taus.
  const auto dir = scratch_dir();
  const std::string in = "adev --input " + phase_dat_csv(dir) + " --col y --taus 1,2.4";
  const auto j = run_resotherm(in + " --json");
  ASSERT_EQ(j.status, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["m"], nlohmann::json::array({2, 5}));
  EXPECT_EQ(doc["rounded_taus"], nlohmann::json::parse(R"([{"asked_s": 2.4, "used_s": 2.5}])"));
  EXPECT_NE(j.err.find("note: tau 2.4 s is off the sample grid: rounded to the nearest m, tau 2.5 s"), std::string::npos) << j.err;
  const auto text = run_resotherm(in);
  EXPECT_NE(text.out.find("note: tau 2.4 s is off the sample grid"), std::string::npos) << text.out;
  EXPECT_FALSE(nlohmann::json::parse(run_resotherm("adev --json --input " + phase_dat_csv(dir) + " --col y").out)
                   .contains("rounded_taus"));
}

// An α not identified (under 8 averages) but taken from a longer-averaged
// factor is marked in the table as it is labelled in the JSON.
TEST(AdevCli, TheTableMarksEveryAlphaTakenFromAnotherFactor) {
  const auto csv = phase_dat_csv(scratch_dir());
  const std::string args = "adev --input " + csv + " --col y --rate-hz 1 --stat mdev --taus all";
  const auto j = nlohmann::json::parse(run_resotherm(args + " --json").out);
  const auto text = run_resotherm(args);
  ASSERT_EQ(text.status, 0) << text.err;
  std::size_t borrowed = 0, marked = 0;
  for (const auto& method : j["alpha_method"]) borrowed += method == "neighbour";
  for (std::size_t p = text.out.find("* "); p != std::string::npos; p = text.out.find("* ", p + 1)) ++marked;
  ASSERT_GT(borrowed, 0u);
  EXPECT_EQ(marked, borrowed) << text.out;
  EXPECT_NE(text.out.find("*: under 8 averages, not identified"), std::string::npos);
}

TEST(AdevCli, ReadsStdin) {
  std::string text = "time_s,rate_dph\n";
  for (int i = 0; i < 64; ++i) text += std::to_string(i) + "," + std::to_string(i % 3) + "\n";
  const auto r = run_resotherm("adev --input - --json", text);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["n_samples"], 64);
  EXPECT_EQ(j["tau_s"].size(), 5u);  // m = 1..16 (N/4)
}

TEST(StabilityCli, JsonKeysAndTwoWindowRule) {
  const auto dir = scratch_dir();
  std::string text = "time_s,rate_comp\n";
  for (int i = 0; i < 40; ++i) text += std::to_string(i) + "," + std::to_string(i / 10 % 2 == 0 ? 5 : 7) + "\n";
  write_file(dir / "s.csv", text);
  const auto r = run_resotherm("stability --input " + (dir / "s.csv").string() + " --col rate_comp --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["mean"].get<double>(), 6.0);
  EXPECT_NEAR(j["stability"].get<double>(), std::sqrt(4.0 / 3.0), 1e-12);  // means 5,7,5,7
  EXPECT_DOUBLE_EQ(j["tau_s"].get<double>(), 10.0);
  EXPECT_EQ(j["n_windows"], 4);
  const auto one = run_resotherm("stability --input " + (dir / "s.csv").string() + " --col rate_comp --tau 25");
  EXPECT_EQ(one.status, 1);
  EXPECT_NE(one.err.find("at least 2 windows"), std::string::npos) << one.err;
  const auto txt = run_resotherm("stability --input " + (dir / "s.csv").string() + " --col rate_comp");
  EXPECT_NE(txt.out.find("tau = 10 s"), std::string::npos) << txt.out;
}

}  // namespace
}  // namespace resotherm::test
