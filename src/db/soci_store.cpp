// CalibrationStore on SOCI: one implementation for SQLite and PostgreSQL,
// the dialects differing only in how a write is serialised.
#include <fmt/core.h>
#include <soci/soci.h>
#include <soci/sqlite3/soci-sqlite3.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "resotherm/db/calibration_store.hpp"
#include "resotherm/db/database_url.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/text/escape.hpp"

namespace resotherm::db {

namespace {

enum class Engine { sqlite, postgresql };

// Key of pg_advisory_xact_lock for schema creation ("RSTHSCH" as a 64-bit
// integer). Writes take no lock: see SociStore::add.
constexpr long long schema_lock_key = 0x5253544853434800LL;

// How long an SQLite connection waits for another station's lock.
constexpr int sqlite_busy_timeout_ms = 60000;

// Turning a new file to WAL upgrades a read lock to a write lock, which
// SQLite refuses at once (waiting could deadlock) while another connection
// does the same: try again, for as long as any other lock is waited for.
void enter_wal_mode(soci::session& sql) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(sqlite_busy_timeout_ms);
  for (;;) {
    try {
      std::string mode;
      sql << "PRAGMA journal_mode = WAL", soci::into(mode);
      return;
    } catch (const soci::sqlite3_soci_error& e) {
      if ((e.result() & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() > deadline) throw;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string this_station() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return std::string(host) + ":" + std::to_string(getpid());
}

// The calibrations table of version 1. Text columns are NOT NULL ('' when
// absent); the summary figures (NULL when unknown) repeat what the model
// document holds, so that SQL users can query them. `later_columns`: those of
// later versions, for a database made at the current version at once.
std::vector<std::string> schema_v1(Engine e, const std::string& later_columns) {
  const std::string id = e == Engine::sqlite ? "id INTEGER PRIMARY KEY AUTOINCREMENT" : "id BIGSERIAL PRIMARY KEY";
  return {
      "CREATE TABLE IF NOT EXISTS calibrations ("
      " " + id + ","
      " unit_id TEXT NOT NULL,"
      " version INTEGER NOT NULL,"
      " status TEXT NOT NULL,"
      " error TEXT NOT NULL,"
      " recorded_at TEXT NOT NULL,"
      " station TEXT NOT NULL,"
      " input TEXT NOT NULL,"
      " input_sha256 TEXT NOT NULL,"
      " calibration_s DOUBLE PRECISION,"
      " method TEXT NOT NULL,"
      " k_hz_per_c DOUBLE PRECISION,"
      " f0_hz DOUBLE PRECISION,"
      " thermometer_residual_sd_hz DOUBLE PRECISION,"
      " bias_residual_sd DOUBLE PRECISION,"
      " bias_coefficients TEXT NOT NULL,"   // JSON array, ascending powers, rate unit
      " points INTEGER NOT NULL,"
      " model_json TEXT NOT NULL," + later_columns +
      " UNIQUE (unit_id, version))",
      "CREATE INDEX IF NOT EXISTS calibrations_by_unit ON calibrations (unit_id, version)",
  };
}

// Version 2: the bias stability of the calibration log after its own
// compensation and its τ (CalibrationRecord), NULL for older rows.
const std::vector<std::string> columns_v2 = {"bias_stability_after DOUBLE PRECISION", "stability_tau_s DOUBLE PRECISION"};

// An engine's message on one line, without SOCI's own parts: the backend
// function that raised it ("sqlite3_statement_backend::prepare: ") and the
// statement quoted after it (" while preparing \"SELECT ...\"").
std::string engine_message(std::string msg) {
  for (char& c : msg)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  for (const char* tail : {" while preparing \"", " while executing \"", " while fetching"})
    if (const auto at = msg.find(tail); at != std::string::npos) msg.erase(at);
  const auto colon = msg.find(": ");
  if (colon != std::string::npos && msg.find("::") < colon &&
      msg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_:") == colon + 1)
    msg.erase(0, colon + 2);
  while (!msg.empty() && (msg.back() == ' ' || msg.back() == '.')) msg.pop_back();
  return text::terminal(msg);
}

class Transaction {
 public:
  Transaction(soci::session& sql, Engine engine, long long lock_key) : sql_(sql) {
    if (engine == Engine::sqlite) {
      // IMMEDIATE takes the write lock now (waiting up to the busy timeout),
      // so two writers never both read the same next version.
      sql_ << "BEGIN IMMEDIATE";
    } else {
      sql_ << "BEGIN";
      int one = 0;
      sql_ << "SELECT 1 FROM (SELECT pg_advisory_xact_lock(" << lock_key << ")) AS l", soci::into(one);
    }
  }
  ~Transaction() {
    if (!done_) try {
        sql_ << "ROLLBACK";
      } catch (...) {
      }
  }
  void commit() {
    sql_ << "COMMIT";
    done_ = true;
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

 private:
  soci::session& sql_;
  bool done_ = false;
};

class SociStore final : public CalibrationStore {
 public:
  SociStore(Engine engine, const std::string& url, const std::string& connect, OpenMode mode)
      : engine_(engine), url_(url) {
    guarded("open", [&] {
      if (engine_ == Engine::sqlite) {
        sql_.open(*soci::factory_sqlite3(), connect);
        // Another station may hold the write lock for a while: wait, not fail.
        sql_ << "PRAGMA busy_timeout = " << sqlite_busy_timeout_ms;
      } else {
        // By name: SOCI loads its backend (libsoci_postgresql, libpq and
        // their 20 libraries) only now, not at every start of the command
        // (10 ms of CPU each time, docs/benchmarks.md).
        sql_.open("postgresql", connect);
        sql_ << "SET client_min_messages = WARNING";  // no NOTICE for IF NOT EXISTS
        // The commands that read cannot write, whatever they run.
        if (mode == OpenMode::existing) sql_ << "SET SESSION CHARACTERISTICS AS TRANSACTION READ ONLY";
      }
    });
    // Before anything is written: a database that is someone else's is
    // left as it is.
    schema_at_ = owned_schema_version();
    if (mode == OpenMode::existing) {
      if (schema_at_ == 0)
        throw StoreError(
            fmt::format("{}: not a resotherm calibration database (no schema_version table)", redact_url(url_)));
      return;
    }
    guarded("open", [&] {
      if (engine_ == Engine::sqlite) {
        enter_wal_mode(sql_);
        // WAL with synchronous NORMAL: no fsync per commit (one per
        // checkpoint), the database always consistent; a power cut (not a
        // crash of resotherm) may lose the last commits, whose logs remain.
        // FULL cost 11 ms a unit, 16 % of its calibration (docs/benchmarks.md).
        sql_ << "PRAGMA synchronous = NORMAL";
      }
      migrate();
    });
    schema_at_ = schema_version;
  }

  // SQLite: BEGIN IMMEDIATE, the INSERT, COMMIT (local calls). PostgreSQL:
  // the INSERT alone, its own transaction: one round trip to the server
  // instead of five (BEGIN, an advisory lock, the next version, INSERT,
  // COMMIT; docs/benchmarks.md). The next version is read in the INSERT;
  // a station storing the same unit at the same moment makes it find the
  // (unit_id, version) taken, ON CONFLICT skips the row, and it runs again
  // with the other's version in sight.
  int add(const CalibrationRecord& r) override {
    if (const char* why = unit_id_problem(r.unit_id))
      throw StoreError(fmt::format("{}: unit id '{}' {}", redact_url(url_), io::printable(r.unit_id, 64), why));
    set_row(r);
    guarded("write", [&] {
      try {
        insert_row(r.unit_id);
      } catch (...) {
        insert_.reset();  // prepared afresh after an error
        throw;
      }
    });
    return row_.version;
  }

  std::vector<CalibrationRecord> latest() override {
    return select(
        "SELECT " + columns() +
        " FROM calibrations c WHERE version = (SELECT MAX(version) FROM calibrations d WHERE d.unit_id = c.unit_id)"
        " ORDER BY unit_id",
        "");
  }

  std::vector<CalibrationRecord> history(const std::string& unit_id) override {
    return select("SELECT " + columns() + " FROM calibrations WHERE unit_id = :u ORDER BY version", unit_id);
  }

  std::optional<CalibrationRecord> find(const std::string& unit_id, int version) override {
    std::vector<CalibrationRecord> all = history(unit_id);
    if (all.empty()) return std::nullopt;
    if (version == 0) return all.back();
    for (auto& r : all)
      if (r.version == version) return r;
    return std::nullopt;
  }

  int database_schema_version() override {
    int v = 0;
    guarded("read", [&] { sql_ << "SELECT MAX(version) FROM schema_version", soci::into(v); });
    return v;
  }

  std::string engine() const override { return engine_ == Engine::sqlite ? "sqlite" : "postgresql"; }

 private:
  template <typename F>
  void guarded(const char* what, F&& f) {
    try {
      f();
    } catch (const DataError&) {  // StoreError included: already says which database
      throw;
    } catch (const std::exception& e) {
      throw StoreError(fmt::format("{}: cannot {} the calibration database: {}", redact_url(url_), what,
                                   redact_message(engine_message(e.what()), url_)));
    }
  }

  // The schema version of a database that is resotherm's, 0 for one with
  // nothing of resotherm's in it (an SQLite file with no table at all, a
  // PostgreSQL database without resotherm's tables); StoreError, nothing
  // written, for one that is someone else's or whose schema_version cannot
  // be read.
  int owned_schema_version() {
    bool any_table = false, schema_table = false, calibrations_table = false;
    std::vector<std::string> versions;
    guarded("read", [&] {
      const std::string tables = engine_ == Engine::sqlite
                                     ? "SELECT name FROM sqlite_master WHERE type = 'table'"
                                     : "SELECT CAST(table_name AS TEXT) FROM information_schema.tables"
                                       " WHERE table_schema = current_schema()";
      soci::rowset<std::string> names = (sql_.prepare << tables);
      for (const std::string& n : names) {
        any_table = true;
        schema_table = schema_table || n == "schema_version";
        calibrations_table = calibrations_table || n == "calibrations";
      }
      if (!schema_table) return;
      soci::rowset<std::string> rows =
          (sql_.prepare << "SELECT COALESCE(CAST(version AS TEXT), '') FROM schema_version");
      for (const std::string& v : rows) versions.push_back(v);
    });
    const std::string not_ours = fmt::format("{}: not a resotherm calibration database (", redact_url(url_));
    if (!schema_table) {
      if (calibrations_table || (engine_ == Engine::sqlite && any_table))
        throw StoreError(fmt::format("{}tables but no schema_version; left as it is)", not_ours));
      return 0;
    }
    if (versions.empty())
      throw StoreError(fmt::format("{}its schema_version table is empty; left as it is)", not_ours));
    int at = 0;
    for (const std::string& v : versions) {
      const bool digits = !v.empty() && v.size() < 6 && v.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || std::stoi(v) < 1)
        throw StoreError(fmt::format("{}schema_version holds '{}'; left as it is)", not_ours, io::printable(v, 32)));
      at = std::max(at, std::stoi(v));
    }
    if (at > schema_version)
      throw StoreError(fmt::format("{}: the database has schema version {}, newer than this resotherm's {}",
                                   redact_url(url_), at, schema_version));
    if (!calibrations_table) throw StoreError(fmt::format("{}no calibrations table; left as it is)", not_ours));
    return at;
  }

  // Creates the schema or brings it to schema_version, one transaction
  // under the schema lock: a second station starting at the same moment
  // waits, then finds the tables made.
  void migrate() {
    Transaction tr(sql_, engine_, schema_lock_key);
    sql_ << "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL, applied_at TEXT NOT NULL)";
    int at = 0;
    soci::indicator ind = soci::i_ok;
    sql_ << "SELECT MAX(version) FROM schema_version", soci::into(at, ind);
    if (ind == soci::i_null) at = 0;
    if (at > schema_version)
      throw StoreError(fmt::format("{}: the database has schema version {}, newer than this resotherm's {}",
                                   redact_url(url_), at, schema_version));
    // A new database gets the current schema at once (one schema_version
    // row); an older one each later version in turn.
    const std::string now = utc_now();
    auto applied = [&](int version) {
      sql_ << "INSERT INTO schema_version (version, applied_at) VALUES (:v, :t)", soci::use(version), soci::use(now);
    };
    if (at < 1) {
      std::string later;
      for (const std::string& c : columns_v2) later += " " + c + ",";
      for (const std::string& stmt : schema_v1(engine_, later)) sql_ << stmt;
      applied(schema_version);
    } else if (at < 2) {
      for (const std::string& c : columns_v2) sql_ << "ALTER TABLE calibrations ADD COLUMN " + c;
      applied(2);
    }
    tr.commit();
  }

  // Read from a version-1 database without migrating it: NULL for the
  // later columns.
  std::string columns() const {
    return std::string("unit_id, version, status, error, recorded_at, station, input, input_sha256, calibration_s,"
                       " model_json, ") +
           (schema_at_ >= 2 ? "bias_stability_after, stability_tau_s" : "NULL, NULL");
  }

  std::vector<CalibrationRecord> select(const std::string& query, const std::string& unit) {
    std::vector<CalibrationRecord> out;
    guarded("read", [&] {
      CalibrationRecord r;
      soci::indicator cal_ind = soci::i_ok, stab_ind = soci::i_ok, tau_ind = soci::i_ok;
      soci::details::prepare_temp_type prep = (sql_.prepare << query);
      prep, soci::into(r.unit_id), soci::into(r.version), soci::into(r.status), soci::into(r.error),
          soci::into(r.recorded_at), soci::into(r.station), soci::into(r.input), soci::into(r.input_sha256),
          soci::into(r.calibration_s, cal_ind), soci::into(r.model_json), soci::into(r.stability_after, stab_ind),
          soci::into(r.stability_tau_s, tau_ind);
      if (!unit.empty()) prep, soci::use(unit);
      soci::statement st(prep);
      st.execute(false);
      while (st.fetch()) {
        if (cal_ind == soci::i_null) r.calibration_s = NAN;
        if (stab_ind == soci::i_null) r.stability_after = NAN;
        if (tau_ind == soci::i_null) r.stability_tau_s = NAN;
        out.push_back(r);
      }
    });
    return out;
  }

  // The values of one INSERT, bound by reference to the statement prepared
  // once per store (SQLite and PostgreSQL parse and plan it once).
  struct Row {
    std::string unit, status, error, recorded, station, input, sha, method, coefficients = "[]", model;
    int points = 0, version = 0;
    double cal_s = NAN, k = NAN, f0 = NAN, therm_sd = NAN, bias_sd = NAN, stability = NAN, stability_tau = NAN;
    soci::indicator cal_i{}, k_i{}, f0_i{}, therm_sd_i{}, bias_sd_i{}, stability_i{}, stability_tau_i{};
  };

  void set_row(const CalibrationRecord& r) {
    Row& w = row_;
    w = Row{};
    // The summary columns, from the model document (none for a failed unit).
    if (!r.model_json.empty()) {
      const model::GyroModel m = io::model_from_json(r.model_json, r.unit_id + " model");
      const model::AxisModel& a = m.axis();
      w.k = a.thermometer.k_hz_per_c;
      w.f0 = a.thermometer.f0_hz;
      w.therm_sd = a.thermometer.residual_sd_hz;
      w.bias_sd = a.bias.residual_sd;
      w.method = m.method;
      w.coefficients = nlohmann::json(a.bias.coefficients).dump();
      w.points = static_cast<int>(a.points.size());
    }
    w.unit = r.unit_id;
    w.status = r.status;
    w.error = r.error;
    w.recorded = r.recorded_at.empty() ? utc_now() : r.recorded_at;
    w.station = r.station.empty() ? this_station() : r.station;
    w.input = r.input;
    w.sha = r.input_sha256;
    w.model = r.model_json;
    w.cal_s = r.calibration_s;
    w.stability = r.stability_after;
    w.stability_tau = r.stability_tau_s;
    for (auto [v, i] : {std::pair{w.cal_s, &w.cal_i}, {w.k, &w.k_i}, {w.f0, &w.f0_i}, {w.therm_sd, &w.therm_sd_i},
                        {w.bias_sd, &w.bias_sd_i}, {w.stability, &w.stability_i}, {w.stability_tau, &w.stability_tau_i}})
      *i = std::isfinite(v) ? soci::i_ok : soci::i_null;
  }

  void insert_row(const std::string& unit_id) {
    if (!insert_) prepare_insert();
    if (engine_ == Engine::sqlite) {
      Transaction tr(sql_, engine_, 0);
      if (!insert_->execute(true))
        throw StoreError(fmt::format("{}: no version given under the write lock", redact_url(url_)));
      insert_->fetch();  // steps past RETURNING's row: SQLite commits no statement still running
      tr.commit();
      return;
    }
    for (int attempt = 0; !insert_->execute(true); ++attempt)
      if (attempt == 100)
        throw StoreError(fmt::format("{}: unit {}: no free version after 100 tries", redact_url(url_), unit_id));
  }

  void prepare_insert() {
    Row& w = row_;
    soci::details::prepare_temp_type p = (sql_.prepare <<
        "INSERT INTO calibrations (unit_id, version, status, error, recorded_at, station, input, input_sha256,"
        " calibration_s, method, k_hz_per_c, f0_hz, thermometer_residual_sd_hz, bias_residual_sd,"
        " bias_coefficients, points, model_json, bias_stability_after, stability_tau_s) VALUES (:unit,"
        " (SELECT COALESCE(MAX(version), 0) + 1 FROM calibrations WHERE unit_id = :same_unit), :status, :error,"
        " :recorded, :station, :input, :sha, :cal_s, :method, :k, :f0, :tsd, :bsd, :coef, :points, :model,"
        " :stability, :stability_tau) ON CONFLICT (unit_id, version) DO NOTHING RETURNING version");
    p, soci::use(w.unit), soci::use(w.unit), soci::use(w.status), soci::use(w.error), soci::use(w.recorded),
        soci::use(w.station), soci::use(w.input), soci::use(w.sha), soci::use(w.cal_s, w.cal_i), soci::use(w.method),
        soci::use(w.k, w.k_i), soci::use(w.f0, w.f0_i), soci::use(w.therm_sd, w.therm_sd_i),
        soci::use(w.bias_sd, w.bias_sd_i), soci::use(w.coefficients), soci::use(w.points), soci::use(w.model),
        soci::use(w.stability, w.stability_i), soci::use(w.stability_tau, w.stability_tau_i), soci::into(w.version);
    insert_ = std::make_unique<soci::statement>(p);
  }

  Engine engine_;
  std::string url_;
  int schema_at_ = 0;
  soci::session sql_;
  Row row_;
  std::unique_ptr<soci::statement> insert_;  // after sql_: destroyed before the session
};

}  // namespace

const char* unit_id_problem(const std::string& id) {
  if (id.empty()) return "is empty: a calibration needs a unit id";
  if (id.size() > 200) return "is longer than 200 bytes";
  if (id.front() == '.') return "starts with '.' (it names the unit's exported file)";
  for (const char c : id) {
    if (c == '/' || c == '\\') return "holds a '/' or '\\' (it names the unit's exported file)";
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "holds a control character";
  }
  return nullptr;
}

std::vector<std::string> database_files(const std::string& url) {
  const std::string path = sqlite_path(url);
  if (path.empty()) return {};
  return {path, path + "-wal", path + "-shm"};
}

std::unique_ptr<CalibrationStore> open_store(const std::string& url, OpenMode mode) {
  if (url.rfind("sqlite:", 0) == 0) {
    const std::string path = sqlite_path(url);
    if (path.empty()) throw StoreError("sqlite: URL without a file path (sqlite:PATH)");
    if (mode == OpenMode::existing && !std::filesystem::exists(path))
      throw StoreError(fmt::format("{}: no such database (batch and db import make one)", path));
    // SOCI's sqlite3 backend splits "key=value" pairs at spaces: a path
    // without '=' goes as it is (spaces and all), one with '=' quoted; the
    // commands that read open the file read-only, which takes the quoted form.
    std::string connect = path.find('=') == std::string::npos ? path : "db=\"" + path + "\"";
    if (mode == OpenMode::existing) {
      if (path.find('"') != std::string::npos)
        throw StoreError(fmt::format("{}: a database path holding '\"' cannot be opened read-only", path));
      connect = "db=\"" + path + "\" readonly=1";
    }
    return std::make_unique<SociStore>(Engine::sqlite, url, connect, mode);
  }
  if (is_postgresql_url(url)) return std::make_unique<SociStore>(Engine::postgresql, url, url, mode);
  throw StoreError(fmt::format("'{}': not a database URL (sqlite:PATH or postgresql://...)", redact_url(url)));
}

}  // namespace resotherm::db
