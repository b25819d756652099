// The calibration database on SQLite, what is its own (the common
// specification is store_specification_test.cpp): WAL, file paths, URLs.
#include <gtest/gtest.h>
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
