// The calibration database on a real PostgreSQL server (started by the
// fixture, tests/db/postgres_server.hpp): the store, schema creation raced
// by several stations, and two `batch` processes writing one database at
// once.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "db/postgres_server.hpp"
#include "db/store_records.hpp"
#include "resotherm/db/calibration_store.hpp"
#include "support/cli.hpp"

namespace resotherm::db {
namespace {

// The common specification is store_specification_test.cpp; here what is
// PostgreSQL's own.
class Postgres : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!server().available()) GTEST_SKIP() << "PostgreSQL tests skipped: " << server().why();
  }
  static test::PostgresServer& server() { return test::shared_postgres(); }
};

TEST_F(Postgres, TheSummaryColumnsAreThereForSqlUsers) {
  const std::string url = server().create_database("store_basics");
  auto store = open_store(url);
  store->add(test::ok_record("A", 0.0536));
  CalibrationRecord r = test::ok_record("A", 0.0537);
  r.stability_after = 0.97;
  r.stability_tau_s = 10;
  EXPECT_EQ(store->add(r), 2);
  EXPECT_EQ(server().psql("store_basics", "SELECT k_hz_per_c, bias_stability_after, stability_tau_s, points FROM "
                                          "calibrations WHERE unit_id = 'A' AND version = 2"),
            "0.0537|0.97|10|0\n");
}

TEST_F(Postgres, AnUnreachableServerIsOneLineNamingTheUrl) {
  try {
    open_store("postgresql://postgres:secret@/nothere?host=/nonexistent-socket-dir");
    FAIL();
  } catch (const StoreError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("postgresql://postgres:***@/nothere"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("secret"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

// Six stations start storing at once on a database without the schema: all
// open it, the schema is made once. (The commands that only read make
// nothing: they refuse a database without resotherm's tables.)
TEST_F(Postgres, SchemaCreationRacedBySixStations) {
  const std::string url = server().create_database("schema_race");
  const std::string model = server().socket_dir() + "/race_model.json";
  test::write_file(model, R"({"format": "resotherm-model", "version": 1,
      "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47}, "bias": {"coefficients": [1469.5]}})");
  std::string cmd;
  for (int i = 0; i < 6; ++i)
    cmd += "'" RESOTHERM_EXE "' db --db '" + url + "' import --unit S" + std::to_string(i) + " '" + model +
           "' > /dev/null 2>>'" + server().socket_dir() + "/race.err' & ";
  cmd += "\nfail=0; for j in 1 2 3 4 5 6; do wait -n || fail=1; done; exit $fail\n";
  const std::string script = server().socket_dir() + "/race.sh";
  test::write_file(script, cmd);
  EXPECT_EQ(std::system(("bash '" + script + "'").c_str()), 0) << test::read_file(server().socket_dir() + "/race.err");
  EXPECT_EQ(server().psql("schema_race", "SELECT count(*) FROM schema_version"), "1\n");
  EXPECT_EQ(server().psql("schema_race", "SELECT count(*) FROM calibrations"), "6\n");
  const auto read = test::run_resotherm("db --db '" + server().create_database("empty_read") + "' units");
  EXPECT_EQ(read.status, 1);
  EXPECT_NE(read.err.find("not a resotherm calibration database (no schema_version table)"), std::string::npos);
  EXPECT_EQ(server().psql("empty_read", "SELECT count(*) FROM information_schema.tables WHERE table_schema = "
                                        "current_schema()"),
            "0\n");
}

// Two stations, two `batch` processes, one database not yet created: every
// unit stored exactly once, no error.
TEST_F(Postgres, TwoBatchProcessesWriteOneDatabaseAtOnce) {
  const auto dir = test::scratch_dir();
  const auto sim = test::run_resotherm("simulate --scenario paper-chamber --lot 12 --seed 11 --out '" +
                                       (dir / "lot").string() + "'");
  ASSERT_EQ(sim.status, 0) << sim.err;
  // Station a gets the odd units, station b the even ones.
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  for (int i = 1; i <= 12; ++i) {
    const std::string name = "U" + std::string(i < 10 ? "00" : "0") + std::to_string(i) + ".csv";
    std::filesystem::rename(dir / "lot" / name, dir / (i % 2 ? "a" : "b") / name);
  }
  const std::string url = server().create_database("two_stations");
  const std::string cmd =
      "'" RESOTHERM_EXE "' batch --input-dir '" + (dir / "a").string() + "' --db '" + url +
      "' --jobs 2 --bias-order 2 > '" + (dir / "a.out").string() + "' 2>&1 & a=$!; '" RESOTHERM_EXE
      "' batch --input-dir '" + (dir / "b").string() + "' --db '" + url + "' --jobs 2 --bias-order 2 > '" +
      (dir / "b.out").string() + "' 2>&1 & b=$!; wait $a; ra=$?; wait $b; rb=$?; exit $((ra + rb))";
  test::write_file(dir / "two.sh", cmd + "\n");
  EXPECT_EQ(std::system(("bash '" + (dir / "two.sh").string() + "'").c_str()), 0) << test::read_file(dir / "a.out") << test::read_file(dir / "b.out");
  EXPECT_NE(test::read_file(dir / "a.out").find("6 units: 6 calibrated, 0 failed"), std::string::npos)
      << test::read_file(dir / "a.out");
  EXPECT_NE(test::read_file(dir / "b.out").find("6 units: 6 calibrated, 0 failed"), std::string::npos)
      << test::read_file(dir / "b.out");
  EXPECT_EQ(server().psql("two_stations", "SELECT count(*), count(DISTINCT unit_id), max(version) FROM calibrations"),
            "12|12|1\n");
  EXPECT_EQ(server().psql("two_stations", "SELECT count(*) FROM calibrations WHERE status <> 'ok'"), "0\n");
  EXPECT_EQ(server().psql("two_stations", "SELECT count(*) FROM schema_version"), "1\n");
  // Two stations by name (host:pid).
  EXPECT_EQ(server().psql("two_stations", "SELECT count(DISTINCT station) FROM calibrations"), "2\n");
  // And read back through the command, as a station would.
  const auto units = test::run_resotherm("db --db '" + url + "' units --json");
  ASSERT_EQ(units.status, 0) << units.err;
  EXPECT_EQ(nlohmann::json::parse(units.out).size(), 12u);
}

}  // namespace
}  // namespace resotherm::db
