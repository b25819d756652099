// The calibration database on SQLite, what is its own (the common
// specification is store_specification_test.cpp): WAL, file paths, URLs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "resotherm/db/calibration_store.hpp"
#include "db/store_records.hpp"
#include "support/cli.hpp"

namespace resotherm::db {
namespace {

using test::ok_record;

TEST(SqliteStore, UsesWriteAheadLogging) {
  const auto dir = test::scratch_dir();
  auto store = open_store("sqlite:" + (dir / "wal.db").string());
  store->add(ok_record("U1", 0.0536));
  EXPECT_TRUE(std::filesystem::exists(dir / "wal.db-wal"));
}

// Turning a new file to WAL upgrades a read lock to a write lock, which
// SQLite refuses at once, without waiting, while another connection does
// the same: eight stations opening one new file at once must all get in.
TEST(SqliteStore, EightStationsOpenOneNewFileAtOnce) {
  const auto dir = test::scratch_dir();
  for (int round = 0; round < 10; ++round) {
    const std::string url = "sqlite:" + (dir / ("new" + std::to_string(round) + ".db")).string();
    pid_t pids[8];
    for (pid_t& pid : pids) {
      pid = fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        int status = 0;
        try {
          open_store(url)->latest();
        } catch (const std::exception& e) {
          fprintf(stderr, "%s\n", e.what());
          status = 1;
        }
        _exit(status);
      }
    }
    for (pid_t pid : pids) {
      int status = 0;
      waitpid(pid, &status, 0);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "round " << round << ", wait status " << status;
    }
  }
}

TEST(SqliteStore, PathsWithSpacesAndEqualsSigns) {
  const auto dir = test::scratch_dir();
  for (const char* name : {"line db.sqlite", "a=b c.db"}) {
    std::filesystem::create_directories(dir / "sub dir");
    const auto path = dir / "sub dir" / name;
    open_store("sqlite:" + path.string())->add(ok_record("U1", 0.05));
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_EQ(open_store("sqlite:" + path.string())->latest().size(), 1u);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "sub"));
}

TEST(SqliteStore, RefusesBadUrls) {
  EXPECT_THROW(open_store("mysql://x"), StoreError);
  EXPECT_THROW(open_store("sqlite:"), StoreError);
  EXPECT_THROW(open_store("sqlite:/nonexistent-dir/x/y.db"), StoreError);
}

TEST(SqliteStore, RedactsPasswords) {
  EXPECT_EQ(redact_url("postgresql://line:secret@db/calib"), "postgresql://line:***@db/calib");
  EXPECT_EQ(redact_url("postgresql://line@db/calib"), "postgresql://line@db/calib");
  EXPECT_EQ(redact_url("sqlite:/a/b.db"), "sqlite:/a/b.db");
}

}  // namespace
}  // namespace resotherm::db
