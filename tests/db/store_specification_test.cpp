// What every calibration store does, whatever the engine: run once on an
// SQLite file and once on the PostgreSQL server of the fixture
// (tests/db/postgres_server.hpp). Engine-specific behaviour is in
// sqlite_store_test.cpp and postgresql_store_test.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

#include "db/postgres_server.hpp"
#include "db/store_records.hpp"
#include "resotherm/db/calibration_store.hpp"
#include "support/cli.hpp"

namespace resotherm::db {
namespace {

struct Engine {
  std::string name;
  // The URL of a new database of that name (unique in the run).
  std::function<std::string(const std::string& name)> fresh;
  // Runs SQL on that database, outside resotherm; false when it could not.
  std::function<bool(const std::string& name, const std::string& sql)> sql;
};

void PrintTo(const Engine& e, std::ostream* os) { *os << e.name; }

std::string sqlite_path(const std::string& name) {
  return (std::filesystem::path(RESOTHERM_TEST_TMP) / "store_specification" / (name + ".db")).string();
}

const Engine engines[] = {
    {"sqlite",
     [](const std::string& name) {
       std::filesystem::create_directories(std::filesystem::path(sqlite_path(name)).parent_path());
       for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(sqlite_path(name) + suffix);
       return "sqlite:" + sqlite_path(name);
     },
     [](const std::string& name, const std::string& sql) {
       if (std::system("command -v sqlite3 >/dev/null") != 0) return false;
       return std::system(("sqlite3 '" + sqlite_path(name) + "' \"" + sql + "\"").c_str()) == 0;
     }},
    {"postgresql",
     [](const std::string& name) { return test::shared_postgres().create_database(name); },
     [](const std::string& name, const std::string& sql) {
       return test::shared_postgres().psql(name, sql).find("ERROR") == std::string::npos;
     }},
};

class StoreSpecification : public ::testing::TestWithParam<Engine> {
 protected:
  // A fresh database named after the test.
  std::string fresh(const std::string& name) { return GetParam().fresh(name + "_" + GetParam().name); }
  bool sql(const std::string& name, const std::string& statement) {
    return GetParam().sql(name + "_" + GetParam().name, statement);
  }
  void SetUp() override {
    if (GetParam().name == "postgresql" && !test::shared_postgres().available())
      GTEST_SKIP() << "PostgreSQL tests skipped: " << test::shared_postgres().why();
  }
};

TEST_P(StoreSpecification, RecalibratingAddsAVersionAndKeepsTheOld) {
  const std::string url = fresh("versions");
  auto store = open_store(url);
  EXPECT_EQ(store->engine(), GetParam().name);
  EXPECT_EQ(store->database_schema_version(), schema_version);
  EXPECT_EQ(store->add(test::ok_record("U1", 0.0536)), 1);
  EXPECT_EQ(store->add(test::ok_record("U2", 0.0540)), 1);
  CalibrationRecord again = test::ok_record("U1", 0.0537);
  again.stability_after = 0.987;
  again.stability_tau_s = 10.0;
  EXPECT_EQ(store->add(again), 2);
  CalibrationRecord failed;
  failed.unit_id = "U3";
  failed.status = status_failed;
  failed.error = "U3.csv:12:5: not a number";
  EXPECT_EQ(store->add(failed), 1);

  const auto latest = store->latest();
  ASSERT_EQ(latest.size(), 3u);
  EXPECT_EQ(latest[0].unit_id, "U1");
  EXPECT_EQ(latest[0].version, 2);
  EXPECT_EQ(latest[0].model_json, test::tiny_model_json("U1", 0.0537));  // byte for byte
  EXPECT_DOUBLE_EQ(latest[0].stability_after, 0.987);
  EXPECT_DOUBLE_EQ(latest[0].stability_tau_s, 10.0);
  EXPECT_TRUE(std::isnan(latest[1].stability_after));  // not given: unknown, not 0
  EXPECT_EQ(latest[2].status, "failed");
  EXPECT_EQ(latest[2].error, "U3.csv:12:5: not a number");
  EXPECT_TRUE(latest[2].model_json.empty());
  EXPECT_TRUE(std::isnan(latest[2].calibration_s));
  EXPECT_DOUBLE_EQ(latest[0].calibration_s, 0.25);
  EXPECT_FALSE(latest[0].recorded_at.empty());
  EXPECT_FALSE(latest[0].station.empty());

  const auto h = store->history("U1");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].model_json, test::tiny_model_json("U1", 0.0536));
  ASSERT_TRUE(store->find("U1", 1));
  EXPECT_EQ(store->find("U1", 1)->model_json, test::tiny_model_json("U1", 0.0536));
  EXPECT_EQ(store->find("U1")->version, 2);
  EXPECT_FALSE(store->find("U1", 3));
  EXPECT_FALSE(store->find("nobody"));
  EXPECT_TRUE(store->history("nobody").empty());
  EXPECT_THROW(store->add(CalibrationRecord{}), StoreError);  // no unit id
  // Unit ids name the exported files: none that would leave the folder.
  for (const char* bad : {"../x", "a/b", ".hidden", "a\\b", "tab\there"})
    EXPECT_THROW(store->add(test::ok_record(bad, 0.05)), StoreError) << bad;
  EXPECT_EQ(store->add(test::ok_record("U2", 0.0541)), 2);    // the store still writes after a refusal

  // Reopened: the same contents, the schema not made again.
  store.reset();
  auto reopened = open_store(url);
  EXPECT_EQ(reopened->latest().size(), 3u);
  EXPECT_EQ(reopened->add(test::ok_record("U2", 0.0542)), 3);
}

TEST_P(StoreSpecification, ANewerSchemaIsRefused) {
  const std::string url = fresh("newer");
  open_store(url).reset();
  // A later resotherm migrated this database further.
  if (!sql("newer", "INSERT INTO schema_version (version, applied_at) VALUES (99, 'later')"))
    GTEST_SKIP() << "no SQL shell for " << GetParam().name;
  try {
    open_store(url);
    FAIL() << "a schema-99 database opened";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
  }
}

// A database of schema 1 (before the stability column) is migrated when
// opened: its rows kept, the stability unknown for them, stored for new ones.
TEST_P(StoreSpecification, ASchemaOneDatabaseIsMigrated) {
  const std::string url = fresh("migrate");
  open_store(url)->add(test::ok_record("OLD", 0.05));
  // Take it back to what resotherm of schema 1 made.
  if (!sql("migrate", "ALTER TABLE calibrations DROP COLUMN bias_stability_after; "
                      "ALTER TABLE calibrations DROP COLUMN stability_tau_s; DELETE FROM schema_version; "
                      "INSERT INTO schema_version (version, applied_at) VALUES (1, 'then')"))
    GTEST_SKIP() << "no SQL shell for " << GetParam().name;
  auto store = open_store(url);
  EXPECT_EQ(store->database_schema_version(), 2);
  CalibrationRecord r = test::ok_record("NEW", 0.05);
  r.stability_after = 1.25;
  r.stability_tau_s = 10.0;
  EXPECT_EQ(store->add(r), 1);
  const auto latest = store->latest();
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_DOUBLE_EQ(latest[0].stability_after, 1.25);  // NEW
  EXPECT_EQ(latest[1].model_json, test::tiny_model_json("OLD", 0.05));
  EXPECT_TRUE(std::isnan(latest[1].stability_after));
  // Migrated once: a second opening changes nothing.
  open_store(url).reset();
  EXPECT_EQ(open_store(url)->database_schema_version(), 2);
}

// Two processes create the schema and write one database at once, both
// recalibrating one shared unit: every record lands once, versions 1..n
// per unit without a gap or a repeat.
TEST_P(StoreSpecification, TwoProcessesAtOnceOnAFreshDatabase) {
  const std::string url = fresh("two");
  constexpr int per_process = 40;
  pid_t pids[2];
  for (int p = 0; p < 2; ++p) {
    pids[p] = fork();
    ASSERT_GE(pids[p], 0);
    if (pids[p] == 0) {
      int status = 0;
      try {
        auto store = open_store(url);
        for (int i = 0; i < per_process; ++i) {
          store->add(test::ok_record("P" + std::to_string(p) + "-" + std::to_string(i), 0.05));
          store->add(test::ok_record("shared", 0.05));
        }
      } catch (const std::exception& e) {
        fprintf(stderr, "child %d: %s\n", p, e.what());
        status = 1;
      }
      _exit(status);
    }
  }
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  auto store = open_store(url);
  EXPECT_EQ(store->latest().size(), 2u * per_process + 1);
  const auto shared = store->history("shared");
  ASSERT_EQ(shared.size(), 2u * per_process);
  for (std::size_t i = 0; i < shared.size(); ++i) EXPECT_EQ(shared[i].version, static_cast<int>(i + 1));
}

INSTANTIATE_TEST_SUITE_P(Engines, StoreSpecification, ::testing::ValuesIn(engines),
                         [](const ::testing::TestParamInfo<Engine>& info) { return info.param.name; });

}  // namespace
}  // namespace resotherm::db
