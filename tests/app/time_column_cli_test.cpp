// Time columns as real loggers write them: a clock's resolution repeats a
// few timestamps (dropped, counted, not refused), a host clock jitters
// (--time-jitter), and a refusal gives the mean rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

using resotherm::test::q;
using resotherm::test::run_resotherm;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

// 1000 samples at 20 ms (± jitter_s). The rows in `tick` carry the time of
// the row before, as a clock too coarse for the rate writes them (the
// sample is real, the step after it two long); the rows in `twice` are
// written a second time, as a logger that repeats a line does.
std::string log_with(const std::vector<int>& tick, const std::vector<int>& twice = {}, double jitter_s = 0.0) {
  std::string csv = "time_s,rate_dps\n";
  char row[96];
  double shown = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const bool again = std::find(tick.begin(), tick.end(), i) != tick.end();
    if (!again) shown = 0.02 * i + jitter_s * std::sin(1.7 * i);
    std::snprintf(row, sizeof row, "%.6f,%.6f\n", shown, std::sin(0.37 * i) + 0.001 * i);
    csv += row;
    if (std::find(twice.begin(), twice.end(), i) != twice.end()) csv += row;
  }
  return csv;
}

nlohmann::json stability_json(const std::string& csv, const std::string& extra, resotherm::test::RunResult* r) {
  const auto p = scratch_dir() / "log.csv";
  write_file(p, csv);
  *r = run_resotherm("stability --input " + q(p) + " --col rate_dps --tau 1 --json " + extra);
  return r->status == 0 ? nlohmann::json::parse(r->out) : nlohmann::json{};
}

TEST(TimeColumn, ACoarseClocksRepeatedTicksAreKept) {
  resotherm::test::RunResult r;
  const auto j = stability_json(log_with({100, 500}), "", &r);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("2 of 1000 rows repeat the time of the row before (the first at line 102): 2 a tick of a "
                       "coarse clock, the step after it two samples long (kept)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(j["n_samples"].get<int>(), 1000) << j.dump();
  EXPECT_DOUBLE_EQ(j["tau0_s"].get<double>(), 0.02);
}

TEST(TimeColumn, ARowWrittenTwiceIsDroppedAndCounted) {
  resotherm::test::RunResult r;
  const auto j = stability_json(log_with({}, {300}), "", &r);
  ASSERT_EQ(r.status, 0) << r.err;
  // Line 303 repeats line 302: 1001 rows read, 1000 samples kept.
  EXPECT_NE(r.err.find("1 of 1001 rows repeat the time of the row before (the first at line 303): 1 written twice, "
                       "one step before the next (dropped)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(j["n_samples"].get<int>(), 1000) << j.dump();
}

TEST(TimeColumn, ManyRepeatedTimestampsAreRefused) {
  std::vector<int> many;
  for (int i = 10; i < 1000; i += 50) many.push_back(i);  // 20 rows: 2 %
  resotherm::test::RunResult r;
  stability_json(log_with(many), "", &r);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("20 of 1000 rows repeat the time of the row before (more than 1 %"), std::string::npos) << r.err;
}

TEST(TimeColumn, JitterIsAcceptedWithinTheToleranceGiven) {
  resotherm::test::RunResult r;
  stability_json(log_with({}, {}, 0.001), "", &r);  // 1 ms on a 20 ms clock: 5 %
  EXPECT_EQ(r.status, 1);
  // The refusal gives the mean rate (50 Hz), not just the median step, and the way out.
  EXPECT_NE(r.err.find("by more than 1 %"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mean rate 49.99"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--time-jitter"), std::string::npos) << r.err;
  const auto j = stability_json(log_with({}, {}, 0.001), "--time-jitter 0.15", &r);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(j["n_samples"].get<int>(), 1000);
  EXPECT_EQ(run_resotherm("stability --input x.csv --col rate_dps --time-jitter 0.7").status, 2);
}

TEST(TimeColumn, CalibrateDropsRepeatedTimestampsToo) {
  // A die-sensor ramp, 0.02 °C per row, bias 0.5 + 0.02·T °/s; two rows repeat their time.
  std::string csv = "time_s,temp_c,gx_dps\n";
  char row[96];
  for (int i = 0; i < 3000; ++i) {
    const double t = (i == 300 || i == 301) ? 299.0 : i;
    const double temp = 10.0 + 0.02 * i;
    std::snprintf(row, sizeof row, "%.3f,%.4f,%.6f\n", t, temp, 0.5 + 0.02 * temp + 0.001 * std::sin(1.3 * i));
    csv += row;
  }
  const auto dir = scratch_dir();
  write_file(dir / "log.csv", csv);
  const auto r = run_resotherm("calibrate --input " + q(dir / "log.csv") + " --sensor-col temp_c --rate-col gx_dps --out " +
                               q(dir / "model.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("2 of 3000 rows dropped: their 'time_s' repeats the row before's"), std::string::npos) << r.err;
}

}  // namespace
