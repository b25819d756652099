#pragma once
// A calibration database URL (calibration_store.hpp): which engine, the
// SQLite file, and the URL as it may be shown. Every place a URL is shown,
// printed, stored or written into a reproducing command shows
// redact_url(url); an engine's message about it goes through
// redact_message, so that a password never leaves the process.
#include <string>

namespace resotherm::db {

// The file of an sqlite:PATH (or sqlite://PATH) URL; "" for another URL.
std::string sqlite_path(const std::string& url);

// postgresql://... or postgres://... (a libpq URI).
bool is_postgresql_url(const std::string& url);

// The URL with every credential replaced by "***": the password of the
// user information (scheme://user:PASSWORD@host; a password may hold '@',
// '/' or '?', so it runs to the last '@' before the first '?' after an
// '@') and the value of each query parameter whose name, percent-decoded,
// is password or sslpassword (libpq connection parameters, PostgreSQL 15
// §34.1.2). Where the two readings overlap, more is hidden, never less.
// Anything without "://" comes back as it is.
std::string redact_url(const std::string& url);

// `message` with every credential of `url`, as written and percent-decoded,
// replaced by "***" (an engine's error may quote part of the URL).
std::string redact_message(std::string message, const std::string& url);

}  // namespace resotherm::db
