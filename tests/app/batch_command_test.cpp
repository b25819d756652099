// A production lot end to end through the command: a simulated lot of
// 30 units with spread, one planted out of family and one broken log,
// calibrated by `batch` into SQLite; k against each unit's truth, the
// failed unit, the outliers, and a model taken back out of the database.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

using nlohmann::json;

class LotBatch : public ::testing::Test {
 protected:
  // One lot for the suite (30 simulations and calibrations are the cost).
  static void SetUpTestSuite() {
    // Per process: ctest runs each test of the suite in its own process, in parallel.
    dir_ = std::filesystem::path(RESOTHERM_TEST_TMP) / ("LotBatch-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    sim_ = run_resotherm("simulate --scenario paper-chamber --lot 30 --lot-outlier 13 --seed 5 --out '" +
                         (dir_ / "lot").string() + "'");
    // A broken log: a cell that is not a number in the frequency column.
    write_file(dir_ / "lot" / "U031.csv",
               "time_s,chamber_temp_c,case_temp_c,freq_hz,rate_dph\n0,-10,-10,3836.9,1840\n1,-10,-10,x3836.9,1840\n");
    batch_ = run_resotherm("batch --input-dir '" + (dir_ / "lot").string() + "' --db sqlite:'" +
                           (dir_ / "line.db").string() + "' --jobs 2 --bias-order 2");
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::string db() { return "sqlite:'" + (dir_ / "line.db").string() + "'"; }
  static json truth() { return json::parse(read_file(dir_ / "lot" / "lot_truth.json")); }

  static inline std::filesystem::path dir_;
  static inline RunResult sim_, batch_;
};

TEST_F(LotBatch, EveryGoodUnitIsStoredWithKWithinTwoPerCentOfItsTruth) {
  ASSERT_EQ(sim_.status, 0) << sim_.err;
  EXPECT_EQ(batch_.status, 1) << batch_.out << batch_.err;  // one unit failed
  EXPECT_NE(batch_.out.find("31 units: 30 calibrated, 1 failed"), std::string::npos) << batch_.out;
  EXPECT_NE(batch_.err.find("1 of 31 units failed"), std::string::npos) << batch_.err;
  const auto units = run_resotherm("db --db " + db() + " units --json");
  ASSERT_EQ(units.status, 0) << units.err;
  const json j = json::parse(units.out);
  ASSERT_EQ(j.size(), 31u);
  std::map<std::string, json> by_id;
  for (const auto& u : j) by_id[u["unit_id"].get<std::string>()] = u;
  const json t = truth();
  ASSERT_EQ(t["units"].size(), 30u);
  double worst = 0.0;
  for (const auto& u : t["units"]) {
    const std::string id = u["unit_id"];
    ASSERT_TRUE(by_id.count(id)) << id;
    const json& s = by_id[id];
    ASSERT_EQ(s["status"], "ok") << id << ": " << s["error"];
    EXPECT_EQ(s["version"], 1);
    const double rel = std::abs(s["k_hz_per_c"].get<double>() / u["k_hz_per_c"].get<double>() - 1.0);
    EXPECT_LT(rel, 0.02) << id;
    worst = std::max(worst, rel);
    EXPECT_EQ(s["bias_coefficients"].size(), 3u);
    EXPECT_EQ(s["input_sha256"].get<std::string>().size(), 64u);
    // The calibration log's bias stability after its own compensation, in
    // the rate's unit at τ = 10 s (its value: tests/workflow/calibrate_test.cpp).
    ASSERT_TRUE(s["stability_after"].is_number()) << id;
    EXPECT_GT(s["stability_after"].get<double>(), 0.0) << id;
    EXPECT_EQ(s["stability_tau_s"], 10.0);
    EXPECT_EQ(s["rate_unit"], "°/h");
  }
  const auto table = run_resotherm("db --db " + db() + " units");
  EXPECT_NE(table.out.find("stability after"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find(" °/h (τ 10 s)"), std::string::npos) << table.out;
  std::cout << "[ lot     ] worst |k/k_true - 1| over 30 units: " << worst << "\n";
  // The broken log: failed, with its error naming the file.
  const json& broken = by_id["U031"];
  EXPECT_EQ(broken["status"], "failed");
  EXPECT_TRUE(broken["stability_after"].is_null());
  ASSERT_TRUE(broken["error"].is_string());
  EXPECT_NE(broken["error"].get<std::string>().find("U031.csv"), std::string::npos) << broken["error"];
  EXPECT_TRUE(broken["k_hz_per_c"].is_null());
  // One line per unit on stdout.
  for (int i = 1; i <= 31; ++i) {
    char id[8];
    std::snprintf(id, sizeof id, "U%03d", i);
    EXPECT_NE(batch_.out.find(std::string(id) + "  "), std::string::npos) << id;
  }
}

TEST_F(LotBatch, ThePlantedUnitIsFlaggedWithAtMostOneFalseAlarm) {
  const auto stats = run_resotherm("db --db " + db() + " stats --json");
  ASSERT_EQ(stats.status, 0) << stats.err;
  const json s = json::parse(stats.out);
  EXPECT_EQ(s["units"], 31);
  EXPECT_EQ(s["calibrated"], 30);
  EXPECT_EQ(s["failed"], 1);
  std::set<std::string> flagged;
  bool planted_by_k = false;
  for (const auto& o : s["outliers"]) {
    flagged.insert(o["unit_id"].get<std::string>());
    if (o["unit_id"] == "U013" && o["quantity"] == "k_hz_per_c") planted_by_k = true;
  }
  EXPECT_TRUE(planted_by_k) << stats.out;
  flagged.erase("U013");
  EXPECT_LE(flagged.size(), 1u) << stats.out;
  std::cout << "[ lot     ] false alarms: " << flagged.size() << "\n";
  // The table names k, f0 and every coefficient.
  const auto text = run_resotherm("db --db " + db() + " stats");
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* q : {"k_hz_per_c", "f0_hz", "bias_c0", "bias_c1", "bias_c2", "bias_residual_sd", "U013"})
    EXPECT_NE(text.out.find(q), std::string::npos) << q << "\n" << text.out;
}

TEST_F(LotBatch, AModelIsNotWrittenOverTheDatabase) {
  const std::string before = read_file(dir_ / "line.db");
  const auto r = run_resotherm("db --db " + db() + " model --unit U005 --out '" + (dir_ / "line.db").string() + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("line.db: is the input"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir_ / "line.db"), before);
  EXPECT_EQ(run_resotherm("db --db " + db() + " units").status, 0);
}

TEST_F(LotBatch, AModelFromTheDatabaseCompensatesAsTheFileModelDid) {
  const auto d = dir_ / "compare";
  std::filesystem::create_directories(d);
  const std::string lot = (dir_ / "lot").string();
  ASSERT_EQ(run_resotherm("db --db " + db() + " model --unit U005 --out '" + (d / "db.json").string() + "'").status, 0);
  const auto cal = run_resotherm("calibrate --input '" + lot + "/U005.csv' --unit-id U005 --bias-order 2 --out '" +
                                 (d / "file.json").string() + "'");
  ASSERT_EQ(cal.status, 0) << cal.err;
  // The same fit: the models differ at most in the provenance date.
  json a = json::parse(read_file(d / "db.json")), b = json::parse(read_file(d / "file.json"));
  a["provenance"].erase("date");
  b["provenance"].erase("date");
  EXPECT_EQ(a, b);
  ASSERT_EQ(run_resotherm("simulate --scenario paper-static --duration 600 --seed 9 --out '" + (d / "run.csv").string() +
                          "'").status, 0);
  for (const char* m : {"db", "file"}) {
    const auto c = run_resotherm("compensate --model '" + (d / (std::string(m) + ".json")).string() + "' --input '" +
                                 (d / "run.csv").string() + "' --out '" + (d / (std::string(m) + "_comp.csv")).string() + "'");
    ASSERT_EQ(c.status, 0) << c.err;
  }
  EXPECT_EQ(read_file(d / "db_comp.csv"), read_file(d / "file_comp.csv"));
  EXPECT_GT(read_file(d / "db_comp.csv").size(), 1000u);
}

TEST_F(LotBatch, RecalibratingAddsAVersionAndHistoryShowsBoth) {
  const auto d = dir_ / "again";
  std::filesystem::create_directories(d);
  std::filesystem::copy_file(dir_ / "lot" / "U002.csv", d / "U002.csv");
  const auto again = run_resotherm("batch --input-dir '" + d.string() + "' --db " + db() + " --bias-order 2");
  ASSERT_EQ(again.status, 0) << again.out << again.err;
  EXPECT_NE(again.out.find("U002  ok      v2"), std::string::npos) << again.out;
  const auto h = run_resotherm("db --db " + db() + " history --unit U002 --json");
  ASSERT_EQ(h.status, 0) << h.err;
  const json j = json::parse(h.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["version"], 1);
  EXPECT_EQ(j[1]["version"], 2);
  EXPECT_EQ(j[0]["k_hz_per_c"], j[1]["k_hz_per_c"]);  // the same log, the same fit
  const auto v1 = run_resotherm("db --db " + db() + " model --unit U002 --version 1 --out -");
  ASSERT_EQ(v1.status, 0);
  EXPECT_NE(v1.out.find("\"resotherm-model\""), std::string::npos);
}

TEST_F(LotBatch, ExportAndImportRoundTrip) {
  const auto d = dir_ / "export";
  const auto e = run_resotherm("db --db " + db() + " export --out '" + d.string() + "'");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.out.find("30 models"), std::string::npos) << e.out;  // the failed unit has none
  EXPECT_TRUE(std::filesystem::exists(d / "U013.json"));
  const std::string fresh = "sqlite:'" + (dir_ / "imported.db").string() + "'";
  const auto i = run_resotherm("db --db " + fresh + " import '" + (d / "U013.json").string() + "' '" +
                               (d / "U014.json").string() + "'");
  ASSERT_EQ(i.status, 0) << i.err;
  const json units = json::parse(run_resotherm("db --db " + fresh + " units --json").out);
  ASSERT_EQ(units.size(), 2u);
  EXPECT_EQ(units[0]["unit_id"], "U013");  // from the model's provenance
  EXPECT_TRUE(units[0]["stability_after"].is_null());  // a model file does not say it
  const auto m = run_resotherm("db --db " + fresh + " model --unit U013 --out -");
  EXPECT_EQ(m.out, read_file(d / "U013.json"));
}

TEST_F(LotBatch, FleetReportDrawsTheLotAndLinksTheUnitsReports) {
  const auto d = dir_ / "fleet";
  std::filesystem::create_directories(d / "U005");
  write_file(d / "U005" / "index.html", "<html>U005's own report</html>");
  const auto r = run_resotherm("report --db " + db() + " --out '" + d.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("6 figures"), std::string::npos) << r.out;  // k, f0, c0, c1, c2 histograms and the curves
  for (const char* f : {"fleet_hist_k.svg", "fleet_hist_f0.svg", "fleet_hist_c0.svg", "fleet_hist_c1.svg",
                        "fleet_hist_c2.svg", "fleet_bias.svg", "fleet_bias.gp", "fleet_bias_outliers.dat"})
    EXPECT_TRUE(std::filesystem::exists(d / f)) << f;
  // The planted unit is drawn among the highlighted curves, by name.
  const std::string gp = read_file(d / "fleet_bias.gp");
  EXPECT_NE(gp.find("outliers = 'U013'"), std::string::npos) << gp;
  EXPECT_EQ(read_file(d / "fleet_bias_outliers.dat").rfind("# temp_c U013\n", 0), 0u);
  const std::string html = read_file(d / "index.html");
  EXPECT_NE(html.find("href=\"U005/index.html\""), std::string::npos);
  EXPECT_NE(html.find("<td><a href=\"U005/index.html\">U005 report</a></td>"), std::string::npos);  // in the units table
  EXPECT_EQ(html.find("href=\"U006/index.html\""), std::string::npos);  // none exists
  EXPECT_NE(html.find("U031"), std::string::npos);                     // the failed unit is listed
  EXPECT_NE(html.find("robust z"), std::string::npos);
  EXPECT_EQ(run_resotherm("report --db " + db() + " --model x.json --out '" + d.string() + "'").status, 2);
  // A fleet report reads no log: a topic is a mistake, not ignored.
  const auto topic = run_resotherm("report --db " + db() + " --topic sensor_gyro --out '" + d.string() + "'");
  EXPECT_EQ(topic.status, 2);
  EXPECT_NE(topic.err.find("--topic"), std::string::npos) << topic.err;
}

// --unit-id-col on a log as a spreadsheet saves it (semicolons, a quoted
// serial holding the delimiter): the file calibrate accepts, batch accepts.
TEST(BatchCommand, UnitIdColumnOfASemicolonLog) {
  const auto d = scratch_dir();
  ASSERT_EQ(run_resotherm("simulate --scenario paper-chamber --seed 2 --out '" + (d / "sim.csv").string() + "'").status, 0);
  std::istringstream in(read_file(d / "sim.csv"));
  std::string text, line;
  for (bool header = true; std::getline(in, line); header = false) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ';');
    text += (header ? "serial;" : "\"SN;0042\";") + line + "\n";
  }
  std::filesystem::create_directories(d / "lot");
  write_file(d / "lot" / "station7.csv", text);
  ASSERT_EQ(run_resotherm("calibrate --input '" + (d / "lot" / "station7.csv").string() + "' --out '" +
                          (d / "m.json").string() + "'").status,
            0);
  const std::string db = "sqlite:'" + (d / "line.db").string() + "'";
  const auto b = run_resotherm("batch --input-dir '" + (d / "lot").string() + "' --db " + db + " --unit-id-col serial");
  ASSERT_EQ(b.status, 0) << b.out << b.err;
  EXPECT_EQ(b.out.rfind("SN;0042  ok      v1", 0), 0u) << b.out;
  const json units = json::parse(run_resotherm("db --db " + db + " units --json").out);
  ASSERT_EQ(units.size(), 1u);
  EXPECT_EQ(units[0]["unit_id"], "SN;0042");
}

// Two logs naming one unit were stored as two versions of it (which one was
// "latest" depended on the threads): refused before anything is written.
TEST(BatchCommand, TwoLogsOfOneUnitIdAreRefused) {
  const auto d = scratch_dir();
  std::filesystem::create_directories(d / "lot");
  for (const char* name : {"a", "b"})
    write_file(d / "lot" / (std::string(name) + ".csv"), "serial,time_s,freq_hz,rate_dph\nSN7,0,3838,100\n");
  const auto b = run_resotherm("batch --input-dir '" + (d / "lot").string() + "' --db sqlite:'" +
                               (d / "line.db").string() + "' --unit-id-col serial --jobs 2");
  EXPECT_EQ(b.status, 2) << b.err;
  EXPECT_NE(b.err.find("a.csv and " + (d / "lot" / "b.csv").string() + " are both unit 'SN7' (column 'serial')"),
            std::string::npos)
      << b.err;
  EXPECT_FALSE(std::filesystem::exists(d / "line.db"));
}

// 1e80 Hz frequency words. One word: the robust rule leaves it out of the
// fit and of the stability after compensation (it gave ~1e159 °/h, stored
// as "ok"); the unit is ok with the clean log's stability. Fifteen in a row
// at two levels are too long for the rule's running median, and the model
// fitted around them leaves a stability far beyond the log's rate (~1800
// °/h): stored as failed with the figure named, not as ok.
TEST(BatchCommand, AnAbsurdFigureIsStoredAsFailedNotOk) {
  const auto d = scratch_dir();
  ASSERT_EQ(run_resotherm("simulate --scenario paper-chamber --seed 5 --out '" + (d / "sim.csv").string() + "'").status, 0);
  const auto glitched = [&](int words) {
    std::istringstream in(read_file(d / "sim.csv"));
    std::string out, line;
    for (int row = 0; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#' && row++ >= 20000 && row <= 20000 + words) {
        // time_s,chamber_temp_c,case_temp_c,freq_hz,...: the fourth field.
        std::size_t at = 0;
        for (int f = 0; f < 3; ++f) at = line.find(',', at) + 1;
        line = line.substr(0, at) + (row <= 20004 ? "1.02e80" : "1.02001e80") + line.substr(line.find(',', at));
      }
      out += line + "\n";
    }
    return out;
  };
  std::filesystem::create_directories(d / "lot");
  write_file(d / "lot" / "A.csv", read_file(d / "sim.csv"));
  write_file(d / "lot" / "B.csv", glitched(15));
  write_file(d / "lot" / "C.csv", glitched(1));
  const std::string db = "sqlite:'" + (d / "line.db").string() + "'";
  const auto b = run_resotherm("batch --input-dir '" + (d / "lot").string() + "' --db " + db);
  EXPECT_EQ(b.status, 1) << b.out << b.err;
  EXPECT_NE(b.out.find("A  ok"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("B  FAILED"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("C  ok"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("bias stability after compensation of "), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("the log's rate scale"), std::string::npos) << b.out;
  const json units = json::parse(run_resotherm("db --db " + db + " units --json").out);
  ASSERT_EQ(units.size(), 3u);
  std::map<std::string, json> by_id;
  for (const auto& u : units) by_id[u["unit_id"].get<std::string>()] = u;
  for (const char* id : {"A", "C"}) {
    EXPECT_EQ(by_id[id]["status"], "ok") << id;
    ASSERT_TRUE(by_id[id]["stability_after"].is_number()) << id;
  }
  const double clean = by_id["A"]["stability_after"].get<double>();
  EXPECT_LT(clean, 10.0);  // °/h
  EXPECT_NEAR(by_id["C"]["stability_after"].get<double>(), clean, 1e-2 * clean);
  const json& bad = by_id["B"];
  EXPECT_EQ(bad["status"], "failed");
  EXPECT_TRUE(bad["stability_after"].is_null());
  ASSERT_TRUE(bad["error"].is_string());
  EXPECT_NE(bad["error"].get<std::string>().find("B.csv: bias stability after compensation"), std::string::npos)
      << bad["error"];
}

TEST(DbCommand, ReadingADatabaseThatIsNotThereMakesNone) {
  const auto dir = scratch_dir();
  for (const char* what : {"units", "stats", "history --unit U1", "model --unit U1 --out m.json"}) {
    const auto r = run_resotherm("db --db 'sqlite:" + (dir / "none.db").string() + "' " + what);
    EXPECT_EQ(r.status, 1) << what;
    EXPECT_NE(r.err.find("none.db: no such database"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "none.db")) << what;
  }
}

// A unit id with a line break is refused in one printable line (it was
// echoed raw, the message split over two lines).
TEST(DbCommand, ABadUnitIdIsRefusedInOnePrintableLine) {
  const auto dir = scratch_dir();
  write_file(dir / "m.json", R"({"format": "resotherm-model", "version": 1,
      "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47}, "bias": {"coefficients": [1469.5]}})");
  const auto r = run_resotherm("db --db 'sqlite:" + (dir / "u.db").string() + "' import --unit \"$(printf 'a\\nb')\" '" +
                               (dir / "m.json").string() + "'");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("unit id 'a?b' holds a control character"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST(BatchCommand, UsageAndBadDatabase) {
  const auto d = scratch_dir();
  EXPECT_EQ(run_resotherm("batch --input-dir '" + d.string() + "/none' --db sqlite:x.db").status, 2);
  write_file(d / "a.txt", "x");
  const auto none = run_resotherm("batch --input-dir '" + d.string() + "' --db sqlite:x.db");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no file matches '*.csv'"), std::string::npos) << none.err;
  write_file(d / "a.csv", "time_s\n");
  const auto bad = run_resotherm("batch --input-dir '" + d.string() + "' --db mysql://x");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("not a database URL"), std::string::npos) << bad.err;
  EXPECT_EQ(run_resotherm("db --db sqlite:'" + (d / "e.db").string() + "' model --unit nobody --out m.json").status, 1);
  const auto help = run_resotherm("batch --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos);
  EXPECT_NE(run_resotherm("db --help").out.find("Examples:"), std::string::npos);
}

}  // namespace
}  // namespace resotherm::test
