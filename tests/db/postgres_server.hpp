#pragma once
// A throwaway PostgreSQL server for the tests: initdb + pg_ctl (Debian
// `postgresql`) in a temporary folder, unix socket only (listen_addresses
// ''), run as the `postgres` user when the tests run as root (the server
// refuses root). Stopped and removed by the destructor, also when a test
// fails. available() is false, with why(), when the binaries are absent.
#include <sys/stat.h>
#include <unistd.h>
#include <pwd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace resotherm::test {

class PostgresServer {
 public:
  PostgresServer() {
    bin_ = find_bin();
    if (bin_.empty()) {
      why_ = "PostgreSQL server binaries not found (/usr/lib/postgresql/*/bin/initdb; Debian package postgresql)";
      return;
    }
    if (geteuid() == 0) {
      const passwd* pw = getpwnam("postgres");
      if (!pw) {
        why_ = "running as root and no 'postgres' user to run the server as";
        return;
      }
      uid_ = pw->pw_uid;
      gid_ = pw->pw_gid;
      as_ = "runuser -u postgres -- ";
    }
    // A short path: a unix socket path must fit in 107 bytes.
    char tmpl[] = "/tmp/resotherm-pg-XXXXXX";
    if (!mkdtemp(tmpl)) {
      why_ = "mkdtemp failed";
      return;
    }
    dir_ = tmpl;
    if (as_.size() && chown(dir_.c_str(), uid_, gid_) != 0) {
      why_ = "cannot hand " + dir_ + " to postgres";
      return;
    }
    const std::string data = dir_ + "/data";
    if (!run(bin_ + "/initdb -D " + data + " -U postgres -A trust --no-sync -E UTF8 >" + dir_ + "/initdb.log 2>&1")) {
      why_ = "initdb failed (see " + dir_ + "/initdb.log)";
      return;
    }
    const std::string opts = "-c listen_addresses='' -c unix_socket_directories='" + dir_ +
                             "' -c fsync=off -c max_connections=40";
    if (!run(bin_ + "/pg_ctl -D " + data + " -l " + dir_ + "/server.log -w -t 60 -o \"" + opts + "\" start >" +
             dir_ + "/pg_ctl.log 2>&1")) {
      why_ = "pg_ctl start failed (see " + dir_ + "/server.log)";
      return;
    }
    started_ = true;
  }
  ~PostgresServer() {
    if (started_) run(bin_ + "/pg_ctl -D " + dir_ + "/data -m fast -w stop >/dev/null 2>&1");
    if (!dir_.empty() && !keep_) {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
    }
  }
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  bool available() const { return started_; }
  const std::string& why() const { return why_; }
  const std::string& socket_dir() const { return dir_; }

  // A fresh database; its libpq URI (unix socket in the query string).
  std::string create_database(const std::string& name) {
    run(bin_ + "/createdb -h " + dir_ + " -U postgres " + name + " >/dev/null 2>&1");
    return url(name);
  }
  std::string url(const std::string& name) const {
    return "postgresql://postgres@/" + name + "?host=" + dir_;
  }
  // Runs SQL through psql; its stdout.
  std::string psql(const std::string& db, const std::string& sql) const {
    const std::string out = dir_ + "/psql.out";
    run(bin_ + "/psql -X -q -t -A -h " + dir_ + " -U postgres -d " + db + " -c \"" + sql + "\" >" + out + " 2>&1");
    std::string text;
    if (FILE* f = std::fopen(out.c_str(), "r")) {
      char buf[4096];
      std::size_t n;
      while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
      std::fclose(f);
    }
    return text;
  }

 private:
  static std::string find_bin() {
    if (const char* env = std::getenv("RESOTHERM_PG_BIN")) return env;
    std::string best;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/usr/lib/postgresql", ec))
      if (std::filesystem::exists(e.path() / "bin" / "initdb") && std::filesystem::exists(e.path() / "bin" / "pg_ctl"))
        if (best.empty() || e.path().string() > best) best = e.path().string();
    return best.empty() ? "" : best + "/bin";
  }
  bool run(const std::string& cmd) const {
    const std::string full = "cd / && " + as_ + cmd;
    return std::system(full.c_str()) == 0;
  }

  std::string bin_, dir_, as_, why_;
  uid_t uid_ = 0;
  gid_t gid_ = 0;
  bool started_ = false;
  bool keep_ = false;
};

// One server for the whole test program, started on first use and stopped
// at exit.
inline PostgresServer& shared_postgres() {
  static PostgresServer server;
  return server;
}

}  // namespace resotherm::test
