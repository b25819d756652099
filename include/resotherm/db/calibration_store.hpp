#pragma once
// The calibration database behind one interface. The URL
// chooses the engine:
//   sqlite:PATH               an SQLite file (one station; WAL, so readers never block the writer)
//   postgresql://...          a PostgreSQL server, any libpq URI (also postgres://), e.g.
//                             postgresql:///calib?host=/run/postgresql  (unix socket)
//                             postgresql://line@db.example/calib
// Both run through SOCI (Debian libsoci-dev). Opening a store to write
// creates the versioned schema or migrates it, safely when several stations
// open the same database at once (BEGIN IMMEDIATE on SQLite, a
// transaction-scoped advisory lock on PostgreSQL); every write is one
// transaction. Opening one to read writes nothing (SQLite read-only, a
// read-only PostgreSQL session). A database that is not resotherm's (tables
// but no schema_version, or a schema_version that is empty or not a
// version) is refused either way, left as it is.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/db/calibration_record.hpp"
#include "resotherm/db/database_url.hpp"
#include "resotherm/error.hpp"

namespace resotherm::db {

// The schema this build writes (2: the stability after compensation); a
// database with a newer one is refused, an older one migrated.
inline constexpr int schema_version = 2;

// A database that cannot be opened, read or written: the URL (password
// hidden) and the engine's message: bad data, told apart from the records'
// own DataErrors so that the engine's message is wrapped once.
struct StoreError : DataError {
  using DataError::DataError;
};

class CalibrationStore {
 public:
  virtual ~CalibrationStore() = default;

  // Stores `record` as the unit's next version, in one transaction; returns
  // the version given. Empty unit ids are refused.
  virtual int add(const CalibrationRecord& record) = 0;
  // Each unit's latest calibration (failed ones included), by unit id.
  virtual std::vector<CalibrationRecord> latest() = 0;
  // Every version of one unit, oldest first (empty: unknown unit).
  virtual std::vector<CalibrationRecord> history(const std::string& unit_id) = 0;
  // One version (0: the latest); nothing when absent.
  virtual std::optional<CalibrationRecord> find(const std::string& unit_id, int version = 0) = 0;
  // The schema version the database is at.
  virtual int database_schema_version() = 0;
  // "sqlite" or "postgresql".
  virtual std::string engine() const = 0;
};

// create: the commands that write (batch, db import): an sqlite: file that
// is not there is made, the schema created or migrated. existing: the
// commands that only read: the database must be there and resotherm's,
// and is opened read-only (no empty database left behind, nothing changed).
enum class OpenMode { create, existing };

// Opens (creating the file or schema as needed). StoreError for a URL of no
// known engine or a database that cannot be opened.
std::unique_ptr<CalibrationStore> open_store(const std::string& url, OpenMode mode = OpenMode::create);

// Why a unit id cannot be stored (it is a file name when models are
// exported: no '/', '\\' or control character, not starting with '.', at
// most 200 bytes), or nullptr.
const char* unit_id_problem(const std::string& unit_id);

// The files of an sqlite: database (the file, its -wal and -shm), none for
// another URL: what an output must not overwrite.
std::vector<std::string> database_files(const std::string& url);

}  // namespace resotherm::db
