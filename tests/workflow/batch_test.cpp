// workflow::run_batch and the lot simulation: per-unit results, a failure
// that stops nothing, the same models whatever --jobs, each unit's truth.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "resotherm/db/calibration_store.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/unit_spread.hpp"
#include "resotherm/workflow/batch.hpp"
#include "resotherm/workflow/lot_simulation.hpp"
#include "support/cli.hpp"

namespace resotherm::workflow {
namespace {

TEST(LotSimulation, UnitsAreSeededPerUnitAndSpreadAsAsked) {
  sim::GyroParameters base;
  const sim::LotSpread spread{};
  // Unit i is the same gyro whatever else is drawn.
  EXPECT_EQ(sim::lot_unit(base, spread, 7, 3).k_hz_per_c, sim::lot_unit(base, spread, 7, 3).k_hz_per_c);
  EXPECT_NE(sim::lot_unit(base, spread, 7, 3).k_hz_per_c, sim::lot_unit(base, spread, 7, 4).k_hz_per_c);
  EXPECT_NE(sim::lot_unit_seed(7, 3), sim::lot_unit_seed(7, 4));
  // The spread: sample SD of k/k_base − 1 over 2000 units near 1.5 % (±5 % of it).
  double sum = 0, sum2 = 0;
  constexpr int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double r = sim::lot_unit(base, spread, 7, i).k_hz_per_c / base.k_hz_per_c - 1.0;
    sum += r;
    sum2 += r * r;
  }
  const double sd = std::sqrt((sum2 - sum * sum / n) / (n - 1));
  EXPECT_NEAR(sd, spread.k_relative_sd, 0.05 * spread.k_relative_sd);
  EXPECT_NEAR(sum / n, 0.0, 4.0 * spread.k_relative_sd / std::sqrt(n));
}

TEST(LotSimulation, WritesEveryUnitAndItsTruth) {
  const auto dir = test::scratch_dir();
  LotRequest req;
  req.scenario = *sim::find_scenario("paper-chamber");
  req.units = 3;
  req.seed = 4;
  req.outliers = {2};
  req.out_dir = (dir / "lot").string();
  const auto truths = write_lot(req);
  ASSERT_EQ(truths.size(), 3u);
  EXPECT_EQ(truths[1].unit_id, "U002");
  EXPECT_TRUE(truths[1].planted);
  const auto plain = sim::lot_unit(req.scenario.gyro, req.spread, 4, 1);
  EXPECT_DOUBLE_EQ(truths[1].k_hz_per_c, plain.k_hz_per_c * req.outlier_k_factor);
  for (const auto& t : truths) EXPECT_TRUE(std::filesystem::exists(dir / "lot" / t.file));
  const auto j = nlohmann::json::parse(test::read_file(dir / "lot" / "lot_truth.json"));
  ASSERT_EQ(j["units"].size(), 3u);
  EXPECT_EQ(j["units"][1]["planted_outlier"], true);
  EXPECT_DOUBLE_EQ(j["units"][2]["k_hz_per_c"].get<double>(), truths[2].k_hz_per_c);
  req.outliers = {4};
  EXPECT_ANY_THROW(lot_truth(req));
}

TEST(Batch, AFailedUnitStopsNothingAndJobsChangeNothing) {
  const auto dir = test::scratch_dir();
  LotRequest req;
  req.scenario = *sim::find_scenario("paper-chamber");
  req.units = 4;
  req.seed = 2;
  req.out_dir = (dir / "lot").string();
  const auto truths = write_lot(req);
  test::write_file(dir / "lot" / "U000.csv", "time_s,freq_hz\n");  // first in name order: no data
  BatchArgs args;
  args.input_dir = (dir / "lot").string();
  args.calibrate.bias_order = 2;
  std::vector<std::string> models[2];
  for (int jobs : {1, 2}) {
    args.jobs = jobs;
    auto store = db::open_store("sqlite:" + (dir / (std::to_string(jobs) + "-jobs.db")).string());
    std::size_t calls = 0;
    const BatchResult r = run_batch(args, *store, [&](const BatchUnit&, std::size_t done, std::size_t total) {
      EXPECT_EQ(done, ++calls);
      EXPECT_EQ(total, 5u);
    });
    EXPECT_EQ(calls, 5u);
    ASSERT_EQ(r.units.size(), 5u);
    EXPECT_EQ(r.failed(), 1u);
    EXPECT_EQ(r.units[0].unit_id, "U000");
    EXPECT_FALSE(r.units[0].ok);
    EXPECT_TRUE(r.units[0].stored);
    EXPECT_NE(r.units[0].error.find("U000.csv"), std::string::npos) << r.units[0].error;
    for (std::size_t i = 1; i < 5; ++i) {
      EXPECT_TRUE(r.units[i].ok) << r.units[i].error;
      EXPECT_EQ(r.units[i].version, 1);
      EXPECT_NEAR(r.units[i].k_hz_per_c / truths[i - 1].k_hz_per_c, 1.0, 0.02);
    }
    for (const auto& rec : store->latest()) {
      if (!rec.ok()) continue;
      // The date is the only thing that may differ between the runs.
      model::GyroModel m = io::model_from_json(rec.model_json, rec.unit_id);
      EXPECT_EQ(m.provenance.unit_id, rec.unit_id);
      m.provenance.date.clear();
      models[jobs - 1].push_back(io::model_to_json(m));
    }
  }
  EXPECT_EQ(models[0], models[1]);
  EXPECT_EQ(models[0].size(), 4u);
}

TEST(Batch, UnitIdFromAColumn) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "log.csv", "# comment\nserial,time_s\n SN-0042 ,0\nSN-0042,1\n");
  EXPECT_EQ(batch_unit_id((dir / "log.csv").string(), ""), "log");
  EXPECT_EQ(batch_unit_id((dir / "log.csv").string(), "serial"), "SN-0042");
  EXPECT_ANY_THROW(batch_unit_id((dir / "log.csv").string(), "nope"));
}

// The files calibrate accepts: a byte order mark, semicolons with decimal
// commas, a quoted cell holding the delimiter, Excel's sep= line, tabs.
TEST(Batch, UnitIdColumnIsReadAsCalibrateReadsTheLog) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "semi.csv", "\xEF\xBB\xBFtime_s;\"serial\";freq_hz\n0;\"SN;7, lot B\";3837,5\n1;x;3837,6\n");
  EXPECT_EQ(batch_unit_id((dir / "semi.csv").string(), "serial"), "SN;7, lot B");
  EXPECT_EQ(batch_unit_id((dir / "semi.csv").string(), "serial", ";"), "SN;7, lot B");
  test::write_file(dir / "sep.csv", "sep=|\ntime_s|serial\n0|\"A|1\"\n");
  EXPECT_EQ(batch_unit_id((dir / "sep.csv").string(), "serial"), "A|1");
  test::write_file(dir / "tab.csv", "time_s\tserial\n0\tT-9\n");
  EXPECT_EQ(batch_unit_id((dir / "tab.csv").string(), "serial"), "T-9");
  // Column 2 of line 3 is empty: said with file, line and column.
  test::write_file(dir / "empty.csv", "# log\ntime_s,serial\n0,\n");
  try {
    batch_unit_id((dir / "empty.csv").string(), "serial");
    FAIL() << "an empty unit id was accepted";
  } catch (const io::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("empty.csv:3:"), std::string::npos) << e.what();
  }
  test::write_file(dir / "header.csv", "time_s,serial\n");
  EXPECT_THROW(batch_unit_id((dir / "header.csv").string(), "serial"), io::DataError);
}

}  // namespace
}  // namespace resotherm::workflow
