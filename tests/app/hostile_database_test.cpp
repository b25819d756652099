// Hostile input on the calibration database and the fleet report: unit ids
// that look like URLs or hold escape sequences, passwords in database URLs,
// SQLite files that are not resotherm's, rows that cannot be read.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "db/postgres_server.hpp"
#include "support/cli.hpp"

namespace resotherm::test {
namespace {

constexpr const char* model_text = R"({"format": "resotherm-model", "version": 1,
    "thermometer": {"k_hz_per_c": 0.0536, "f0_hz": 3837.47}, "bias": {"coefficients": [1469.5, -36.9]}})";

std::string db_of(const std::filesystem::path& file) { return "'sqlite:" + file.string() + "'"; }

// Stores m.json under each id.
void import_units(const std::filesystem::path& dir, const std::string& db, const std::vector<std::string>& ids) {
  write_file(dir / "m.json", model_text);
  for (const auto& id : ids) {
    const auto r = run_resotherm("db --db " + db + " import --unit '" + id + "' " + q(dir / "m.json"));
    ASSERT_EQ(r.status, 0) << id << ": " << r.err;
  }
}

bool have_sqlite3() { return std::system("command -v sqlite3 >/dev/null 2>&1") == 0; }

// Runs SQL on a file with the sqlite3 shell (the tests that need it skip without it).
void sqlite3(const std::filesystem::path& file, const std::string& sql) {
  write_file(file.string() + ".sql", sql);
  ASSERT_EQ(std::system(("sqlite3 " + q(file) + " < " + q(file.string() + ".sql")).c_str()), 0) << sql;
  std::filesystem::remove(file.string() + ".sql");
}

// A unit id is text in a link: never a scheme, a host, a query or a fragment.
TEST(HostileFleet, UnitIdsInLinksArePathPartsNeverSchemesOrFragments) {
  const auto d = scratch_dir();
  const std::string db = db_of(d / "lot.db");
  const std::vector<std::string> ids = {"javascript:alert(1)", "https:", "file:", "U#1", "a?b%c", "U2"};
  import_units(d, db, ids);
  for (const auto& id : ids) {
    std::filesystem::create_directories(d / "reports" / id);
    write_file(d / "reports" / id / "index.html", "<html>own report</html>");
  }
  const auto r = run_resotherm("report --db " + db + " --unit-reports " + q(d / "reports") + " --out " + q(d / "fleet"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(d / "fleet" / "index.html");
  for (const char* bad : {"href=\"javascript:", "href=\"https:", "href=\"file:", "href=\"../reports/U#1",
                          "href=\"../reports/a?b"})
    EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  for (const char* good : {"href=\"../reports/javascript%3Aalert%281%29/index.html\"",
                           "href=\"../reports/https%3A/index.html\"", "href=\"../reports/file%3A/index.html\"",
                           "href=\"../reports/U%231/index.html\"", "href=\"../reports/a%3Fb%25c/index.html\"",
                           "href=\"../reports/U2/index.html\""})
    EXPECT_NE(html.find(good), std::string::npos) << good;
}

// --out not there yet and relative: the links to the units' reports were
// left out (fs::relative against a path that does not exist).
TEST(HostileFleet, LinksAreThereOnAFirstRunIntoANewRelativeFolder) {
  const auto d = scratch_dir();
  import_units(d, db_of(d / "lot.db"), {"U1"});
  std::filesystem::create_directories(d / "reports" / "U1");
  write_file(d / "reports" / "U1" / "index.html", "<html>U1</html>");
  const std::string cmd = "cd " + q(d) + " && '" RESOTHERM_EXE "' report --db sqlite:lot.db --unit-reports reports "
                          "--out fleet >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string html = read_file(d / "fleet" / "index.html");
  EXPECT_NE(html.find("<td><a href=\"../reports/U1/index.html\">U1 report</a></td>"), std::string::npos) << html;
}

// What resotherm prints or writes must not hold the password in a URL.
void expect_no_password(const RunResult& r, const std::string& secret, const std::string& what) {
  EXPECT_EQ(r.out.find(secret), std::string::npos) << what << ": " << r.out;
  EXPECT_EQ(r.err.find(secret), std::string::npos) << what << ": " << r.err;
}

TEST(HostileDatabaseUrl, AnUnreachableServersErrorHidesThePassword) {
  const auto d = scratch_dir();
  // Port 1 on the loopback: refused at once.
  for (const std::string url : {"postgresql://postgres:s3cretPW@127.0.0.1:1/calib",
                                "postgresql://127.0.0.1:1/calib?user=postgres&password=s3cretPW",
                                "postgresql://127.0.0.1:1/calib?pass%77ord=s3cretPW",
                                "postgresql://postgres:s3cretPW%zz@127.0.0.1:1/calib"}) {
    for (const std::string& cmd : {"db --db '" + url + "' units", "report --db '" + url + "' --out " + q(d / "f")}) {
      const auto r = run_resotherm(cmd);
      EXPECT_EQ(r.status, 1) << cmd << r.err;
      EXPECT_NE(r.err.find("***"), std::string::npos) << r.err;
      expect_no_password(r, "s3cretPW", cmd);
    }
  }
  const auto r = run_resotherm("batch --input-dir " + q(d) + " --db 'mysql://u:s3cretPW@h/x'");
  expect_no_password(r, "s3cretPW", "mysql");
}

// A live server (trust authentication takes any password): the batch
// summary, the report's database fact and its reproducing command.
TEST(HostileDatabaseUrl, TheReportAndTheBatchSummaryHideThePassword) {
  PostgresServer server;
  if (!server.available()) GTEST_SKIP() << "PostgreSQL tests skipped: " << server.why();
  const auto d = scratch_dir();
  server.create_database("secrets");
  const std::string url = "postgresql://postgres:s3cretPW@/secrets?host=" + server.socket_dir();
  ASSERT_EQ(run_resotherm("simulate --scenario paper-chamber --lot 2 --seed 3 --out " + q(d / "lot")).status, 0);
  const auto b = run_resotherm("batch --input-dir " + q(d / "lot") + " --db '" + url + "' --bias-order 2");
  EXPECT_EQ(b.status, 0) << b.err;
  expect_no_password(b, "s3cretPW", "batch");
  EXPECT_NE(b.out.find("postgres:***@"), std::string::npos) << b.out;
  const auto r = run_resotherm("report --db '" + url + "' --out " + q(d / "fleet"));
  ASSERT_EQ(r.status, 0) << r.err;
  expect_no_password(r, "s3cretPW", "report");
  const std::string html = read_file(d / "fleet" / "index.html");
  EXPECT_EQ(html.find("s3cretPW"), std::string::npos);
  EXPECT_NE(html.find("resotherm report --db &#39;postgresql://postgres:***@/secrets"), std::string::npos);
}

// The commands that only read never write: a file that is not resotherm's
// is refused in one line and left byte for byte, without -wal or -shm.
TEST(HostileDatabaseFile, ReadingCommandsLeaveAForeignSqliteFileAsItWas) {
  if (!have_sqlite3()) GTEST_SKIP() << "no sqlite3 shell (Debian package sqlite3)";
  const auto d = scratch_dir();
  struct Case {
    const char* name;
    const char* sql;
    const char* why;
  };
  const Case cases[] = {
      {"notes.db", "CREATE TABLE notes (x TEXT); INSERT INTO notes VALUES ('mine');", "tables but no schema_version"},
      {"empty_version.db",
       "CREATE TABLE schema_version (version INTEGER, applied_at TEXT); CREATE TABLE calibrations (x TEXT);",
       "its schema_version table is empty"},
      {"text_version.db",
       "CREATE TABLE schema_version (version INTEGER, applied_at TEXT); INSERT INTO schema_version VALUES ('two', '');"
       " CREATE TABLE calibrations (x TEXT);",
       "schema_version holds 'two'"},
  };
  for (const Case& c : cases) {
    const auto file = d / c.name;
    sqlite3(file, c.sql);
    const std::string before = read_file(file);
    for (const std::string& what : {"db --db " + db_of(file) + " units", "db --db " + db_of(file) + " stats",
                                   "db --db " + db_of(file) + " history --unit U1",
                                   "db --db " + db_of(file) + " model --unit U1 --out " + q(d / "m.json"),
                                   "db --db " + db_of(file) + " export --out " + q(d / "models"),
                                   "report --db " + db_of(file) + " --out " + q(d / "fleet"),
                                   // and the commands that write
                                   "db --db " + db_of(file) + " import --unit U1 " + q(d / "none.json"),
                                   "batch --input-dir " + q(d) + " --pattern '*.csv' --db " + db_of(file)}) {
      if (what.find("import") != std::string::npos) write_file(d / "none.json", model_text);
      if (what.find("batch") != std::string::npos) write_file(d / "x.csv", "time_s,freq_hz,rate_dph\n0,3838,1\n");
      const auto r = run_resotherm(what);
      EXPECT_EQ(r.status, 1) << what;
      EXPECT_NE(r.err.find("not a resotherm calibration database (" + std::string(c.why)), std::string::npos)
          << what << ": " << r.err;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
      EXPECT_EQ(read_file(file), before) << c.name << " changed by " << what;
      EXPECT_FALSE(std::filesystem::exists(file.string() + "-wal")) << what;
      EXPECT_FALSE(std::filesystem::exists(file.string() + "-shm")) << what;
    }
  }
}

// A resotherm database is not changed by reading it either.
TEST(HostileDatabaseFile, ReadingCommandsLeaveResothermsDatabaseAsItWas) {
  const auto d = scratch_dir();
  const std::string db = db_of(d / "lot.db");
  import_units(d, db, {"U1", "U2"});
  const std::string before = read_file(d / "lot.db");
  for (const std::string& what :
       std::vector<std::string>{"units", "stats", "history --unit U1", "model --unit U1 --out " + q(d / "o.json")})
    ASSERT_EQ(run_resotherm("db --db " + db + " " + what).status, 0) << what;
  ASSERT_EQ(run_resotherm("report --db " + db + " --out " + q(d / "fleet")).status, 0);
  EXPECT_EQ(read_file(d / "lot.db"), before);
}

// A database of an older schema (1) is read without being migrated.
TEST(HostileDatabaseFile, AVersionOneDatabaseIsReadWithoutMigrating) {
  if (!have_sqlite3()) GTEST_SKIP() << "no sqlite3 shell (Debian package sqlite3)";
  const auto d = scratch_dir();
  import_units(d, db_of(d / "lot.db"), {"U1"});
  // Back to version 1: without the stability columns (SQLite 3.35 drops columns).
  sqlite3(d / "lot.db", "ALTER TABLE calibrations DROP COLUMN bias_stability_after;"
                        " ALTER TABLE calibrations DROP COLUMN stability_tau_s; UPDATE schema_version SET version = 1;");
  const std::string before = read_file(d / "lot.db");
  const auto r = run_resotherm("db --db " + db_of(d / "lot.db") + " units");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("U1 "), std::string::npos) << r.out;
  EXPECT_EQ(read_file(d / "lot.db"), before);
}

// "outliers: none" when the test never ran: fewer than 5 units, or MAD = 0.
TEST(HostileFleet, StatsSayWhyTheOutlierTestDidNotRun) {
  const auto d = scratch_dir();
  const std::string few = db_of(d / "few.db");
  import_units(d, few, {"U1", "U2", "U3"});
  const auto r = run_resotherm("db --db " + few + " stats");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("no robust z for k_hz_per_c: 3 units with a value, the robust z needs 5"), std::string::npos)
      << r.out;
  const std::string same = db_of(d / "same.db");
  import_units(d, same, {"U1", "U2", "U3", "U4", "U5", "U6"});
  const auto s = run_resotherm("db --db " + same + " stats");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.out.find("no robust z for bias_c0: MAD = 0 (half the units or more share one value)"), std::string::npos)
      << s.out;
  const auto j = nlohmann::json::parse(run_resotherm("db --db " + same + " stats --json").out);
  EXPECT_EQ(j["quantities"][0]["robust_z_skipped"], "MAD = 0 (half the units or more share one value)");
}

// One row whose model cannot be read: the others are listed and counted.
TEST(HostileDatabaseFile, OneCorruptModelRowDoesNotHideTheLot) {
  if (!have_sqlite3()) GTEST_SKIP() << "no sqlite3 shell (Debian package sqlite3)";
  const auto d = scratch_dir();
  import_units(d, db_of(d / "lot.db"), {"U1", "U2", "U3"});
  sqlite3(d / "lot.db", "UPDATE calibrations SET model_json = '{\"format\": 7' WHERE unit_id = 'U2';");
  const auto units = run_resotherm("db --db " + db_of(d / "lot.db") + " units");
  EXPECT_EQ(units.status, 0) << units.err;
  EXPECT_NE(units.out.find("U1 "), std::string::npos);
  EXPECT_NE(units.out.find("U3 "), std::string::npos);
  EXPECT_NE(units.out.find("stored model unreadable"), std::string::npos) << units.out;
  const auto stats = run_resotherm("db --db " + db_of(d / "lot.db") + " stats");
  EXPECT_EQ(stats.status, 0) << stats.err;
  EXPECT_NE(stats.out.find("3 units: 2 calibrated, 1 failed"), std::string::npos) << stats.out;
  EXPECT_NE(stats.out.find("unreadable model (counted as failed): U2 v1"), std::string::npos) << stats.out;
  const auto report = run_resotherm("report --db " + db_of(d / "lot.db") + " --out " + q(d / "fleet"));
  EXPECT_EQ(report.status, 0) << report.err;
  EXPECT_NE(read_file(d / "fleet" / "index.html").find("stored model unreadable"), std::string::npos);
}

// SOCI's function names and the statement it ran are not the user's business.
TEST(HostileDatabaseFile, AnEngineErrorIsOneLineWithoutSociInternals) {
  if (!have_sqlite3()) GTEST_SKIP() << "no sqlite3 shell (Debian package sqlite3)";
  const auto d = scratch_dir();
  sqlite3(d / "odd.db", "CREATE TABLE schema_version (version INTEGER, applied_at TEXT);"
                        " INSERT INTO schema_version VALUES (2, ''); CREATE TABLE calibrations (x TEXT);");
  const auto r = run_resotherm("db --db " + db_of(d / "odd.db") + " units");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot read the calibration database: no such column"), std::string::npos) << r.err;
  for (const char* internal : {"sqlite3_statement_backend", "while preparing", "SELECT"})
    EXPECT_EQ(r.err.find(internal), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

// Escape sequences in a unit id (a file name, or a row of the database)
// never reach the terminal.
TEST(HostileTerminal, EscapeSequencesInUnitIdsAreNotPrinted) {
  const auto d = scratch_dir();
  std::filesystem::create_directories(d / "lot");
  write_file(d / "lot" / "U\x1b[2J\x1b]0;owned\x07.csv", "time_s,freq_hz,rate_dph\n0,3838,1\n");
  const auto b = run_resotherm("batch --input-dir " + q(d / "lot") + " --db " + db_of(d / "lot.db"));
  EXPECT_EQ(b.status, 1) << b.err;
  EXPECT_NE(b.out.find("U?[2J?]0;owned?  FAILED"), std::string::npos) << b.out;
  EXPECT_EQ(b.out.find('\x1b'), std::string::npos);
  EXPECT_EQ(b.err.find('\x1b'), std::string::npos);
  if (!have_sqlite3()) return;
  import_units(d, db_of(d / "u.db"), {"U1"});
  sqlite3(d / "u.db", "UPDATE calibrations SET unit_id = 'U' || char(27) || '[2J', station = char(27) || ']0;t' ||"
                      " char(7), error = 'e' || char(27) || 'c';");
  for (const std::string what : {"units", "history --unit \"$(printf 'U\\033[2J')\"", "stats"}) {
    const auto r = run_resotherm("db --db " + db_of(d / "u.db") + " " + what);
    EXPECT_EQ(r.status, 0) << what << r.err;
    EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << what;
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << what;
  }
}

TEST(HostileOptions, AVersionOfZeroIsRefusedInAShortLine) {
  const auto d = scratch_dir();
  import_units(d, db_of(d / "u.db"), {"U1"});
  const auto r = run_resotherm("db --db " + db_of(d / "u.db") + " model --unit U1 --version 0 --out " + q(d / "x.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.err.size(), 120u) << r.err;
  EXPECT_NE(r.err.find("--version"), std::string::npos) << r.err;
}

// `--out --help`: the value was left out, not a file to be named --help.
TEST(HostileOptions, AnOptionIsNotTakenAsTheValueOfAnother) {
  const auto d = scratch_dir();
  import_units(d, db_of(d / "u.db"), {"U1"});
  const std::string cmd = "cd " + q(d) + " && '" RESOTHERM_EXE "' db --db sqlite:u.db model --unit U1 --out --help"
                          " >out.txt 2>err.txt";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  EXPECT_FALSE(std::filesystem::exists(d / "--help"));
  EXPECT_NE(read_file(d / "err.txt").find("--out: expected a value, not the option --help"), std::string::npos)
      << read_file(d / "err.txt");
}

}  // namespace
}  // namespace resotherm::test
