#include "resotherm/db/database_url.hpp"

#include <gtest/gtest.h>

#include "resotherm/db/calibration_store.hpp"

namespace resotherm::db {
namespace {

TEST(RedactUrl, EveryPasswordIsHidden) {
  const std::pair<const char*, const char*> cases[] = {
      {"postgresql://postgres:s3cretPW@db.example/calib", "postgresql://postgres:***@db.example/calib"},
      {"postgres://u:s3cretPW@h:5432/c?sslmode=require", "postgres://u:***@h:5432/c?sslmode=require"},
      // libpq reads the user information up to the last '@' before the query.
      {"postgresql://u:p@ss/w@rd@h/c", "postgresql://u:***@h/c"},
      {"postgresql:///calib?host=/run/postgresql&password=s3cretPW", "postgresql:///calib?host=/run/postgresql&password=***"},
      {"postgresql://h/c?password=s3cretPW&user=line", "postgresql://h/c?password=***&user=line"},
      {"postgresql://h/c?pass%77ord=s3cretPW", "postgresql://h/c?pass%77ord=***"},
      {"postgresql://h/c?sslpassword=key&password=", "postgresql://h/c?sslpassword=***&password=***"},
      {"postgresql://a:b@h/c?password=d", "postgresql://a:***@h/c?password=***"},
      {"mysql://u:s3cretPW@h/x", "mysql://u:***@h/x"},
  };
  for (const auto& [url, shown] : cases) {
    EXPECT_EQ(redact_url(url), shown) << url;
    EXPECT_EQ(redact_url(redact_url(url)), shown) << url;
  }
}

TEST(RedactUrl, UrlsWithoutCredentialsAreUnchanged) {
  for (const char* url : {"sqlite:line.db", "sqlite:/data/a:b@c.db", "postgresql://line@db.example/calib",
                          "postgresql://db.example:5432/calib", "postgresql:///calib?host=/run/postgresql",
                          "postgresql://h/c?passfile=/x", "postgresql://h/c?q=a@b:c", ""})
    EXPECT_EQ(redact_url(url), url);
}

TEST(RedactMessage, TheEnginesQuoteOfThePasswordIsHiddenAsWrittenAndDecoded) {
  EXPECT_EQ(redact_message("invalid percent-encoded token: \"s3cret%zz\"", "postgresql://u:s3cret%zz@h/c"),
            "invalid percent-encoded token: \"***\"");
  EXPECT_EQ(redact_message("password \"p w\" refused", "postgresql://h/c?password=p%20w"), "password \"***\" refused");
  EXPECT_EQ(redact_message("a * b", "postgresql://u:*@h/c"), "a *** b");  // replaced text not searched again
}

TEST(RedactUrl, StoreErrorsHideThePassword) {
  for (const char* url : {"postgresql://postgres:s3cretPW@127.0.0.1:1/calib",
                          "postgresql://127.0.0.1:1/calib?password=s3cretPW", "postgresql://u:s3cretPW%zz@h/c",
                          "mysql://u:s3cretPW@h/x"}) {
    try {
      open_store(url);
      ADD_FAILURE() << url << " opened";
    } catch (const StoreError& e) {
      EXPECT_EQ(std::string(e.what()).find("s3cretPW"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("***"), std::string::npos) << e.what();
    }
  }
}

TEST(SqlitePath, BothSpellings) {
  EXPECT_EQ(sqlite_path("sqlite:line.db"), "line.db");
  EXPECT_EQ(sqlite_path("sqlite:///data/line.db"), "/data/line.db");
  EXPECT_EQ(sqlite_path("postgresql://h/c"), "");
  EXPECT_TRUE(is_postgresql_url("postgres://h/c"));
  EXPECT_FALSE(is_postgresql_url("sqlite:x"));
}

}  // namespace
}  // namespace resotherm::db
