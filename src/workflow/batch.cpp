#include "resotherm/workflow/batch.hpp"

#include <fmt/core.h>
#include <fnmatch.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "resotherm/io/blanks.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/calibration_input.hpp"
#include "resotherm/workflow/figure_check.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

std::size_t BatchResult::failed() const {
  return static_cast<std::size_t>(std::count_if(units.begin(), units.end(), [](const BatchUnit& u) { return !u.ok; }));
}

// For a terminal: the id and the file are file names, which may hold escape sequences.
std::string batch_unit_line(const BatchUnit& u) {
  const std::string id = text::terminal(u.unit_id), file = text::terminal(u.file);
  if (u.ok)
    return fmt::format("{}  ok      v{}  k {:.6g} Hz/°C  {:.2f} s  {}\n", id, u.version, u.k_hz_per_c, u.calibration_s,
                       file);
  return fmt::format("{}  FAILED  {}{}  {}\n", id, u.stored ? fmt::format("v{}  ", u.version) : "",
                     text::terminal(u.error), file);
}

std::string batch_summary(const BatchResult& result, int jobs, const std::string& redacted_url) {
  const std::size_t n = result.units.size(), failed = result.failed();
  double calib_s = 0.0, store_s = 0.0;
  for (const auto& u : result.units) calib_s += u.calibration_s, store_s += u.store_s;
  return fmt::format("{} units: {} calibrated, {} failed, {:.1f} s with {} jobs -> {}\n", n, n - failed, failed,
                     result.wall_s, jobs, redacted_url) +
         fmt::format("time per unit: calibration {:.3f} s, database write {:.4f} s ({:.2f} % of the calibration)\n",
                     calib_s / static_cast<double>(n), store_s / static_cast<double>(n),
                     calib_s > 0 ? 100.0 * store_s / calib_s : 0.0) +
         // The writes overlap the calibrations: what the lot waited for is the tail.
         fmt::format("database writes overlapped with the calibrations; {:.4f} s after the last one to finish them\n",
                     result.wall_s - result.calibrated_s);
}

std::vector<std::string> batch_inputs(const BatchArgs& args) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(args.input_dir, ec))
    throw RequestError(fmt::format("--input-dir {}: not a folder", args.input_dir));
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(args.input_dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const std::string name = entry.path().filename().string();
    if (fnmatch(args.pattern.c_str(), name.c_str(), 0) == 0) files.push_back(entry.path().string());
  }
  if (ec) throw RequestError(fmt::format("--input-dir {}: {}", args.input_dir, ec.message()));
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw RequestError(fmt::format("--input-dir {}: no file matches '{}'", args.input_dir, args.pattern));
  return files;
}

std::string batch_unit_id(const std::string& path, const std::string& unit_id_col, const std::string& delimiter) {
  if (unit_id_col.empty()) return std::filesystem::path(path).stem().string();
  // The reader calibrate uses: the same delimiters, quoting, BOM, sep= line.
  io::CsvReader reader(path, {.delimiter = io::delimiter_option(delimiter)});
  const std::size_t col = reader.column(unit_id_col);
  if (!reader.next()) throw io::DataError(fmt::format("{}: no data row to read '{}' from", path, unit_id_col));
  const std::string id(io::trim_blanks(reader.cell(col)));
  if (id.empty()) reader.fail(col, "empty");
  return id;
}

namespace {

// Two logs under one unit id would be stored as versions of one unit (which
// is "latest" then depends on the threads): refused before any work. A log
// whose id cannot be read fails on its own in the batch.
void refuse_shared_unit_ids(const BatchArgs& args, const std::vector<std::string>& files) {
  std::map<std::string, std::string> id_file;
  for (const std::string& f : files) {
    std::string id;
    try {
      id = batch_unit_id(f, args.unit_id_col, args.calibrate.delimiter);
    } catch (const std::exception&) {
      continue;
    }
    const auto [it, fresh] = id_file.emplace(id, f);
    if (!fresh)
      throw RequestError(fmt::format(
          "{} and {} are both unit '{}'{}: each log needs a unit id of its own", it->second, f, io::printable(id, 64),
          args.unit_id_col.empty() ? " (their file names)" : fmt::format(" (column '{}')", args.unit_id_col)));
  }
}

BatchResult run_batch_of(const BatchArgs& args, const std::vector<std::string>& files, db::CalibrationStore& store,
                         const BatchProgress& progress) {
  if (args.jobs < 1 || args.jobs > 256) throw RequestError("--jobs: expected 1 to 256");
  const auto t0 = std::chrono::steady_clock::now();
  BatchResult result;
  result.units.resize(files.size());
  std::atomic<std::size_t> next{0};
  // The workers hand each finished unit to one writer (the store is one
  // session), which commits it, one transaction per unit as durable as the
  // engine makes it, while they calibrate the next units: the database's
  // latency (PostgreSQL's commit waits for its WAL flush) overlaps the
  // calibrations instead of adding to them. A unit is reported once stored.
  std::deque<std::pair<std::size_t, db::CalibrationRecord>> queue;
  std::mutex queue_mutex;
  std::condition_variable queued;
  bool calibrations_done = false;
  std::thread writer([&] {
    for (std::size_t done = 1;; ++done) {
      std::unique_lock<std::mutex> lock(queue_mutex);
      queued.wait(lock, [&] { return !queue.empty() || calibrations_done; });
      if (queue.empty()) return;
      auto [i, rec] = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      BatchUnit& u = result.units[i];
      const auto ts = std::chrono::steady_clock::now();
      try {
        u.version = store.add(rec);
        u.stored = true;
      } catch (const std::exception& e) {
        // The calibration is lost for the database: the unit counts as failed.
        u.ok = false;
        u.error = fmt::format("{}{}not stored: {}", u.error, u.error.empty() ? "" : "; ", one_line(e.what()));
      }
      u.store_s = seconds_since(ts);
      if (progress) progress(u, done, files.size());
    }
  });

  auto work = [&] {
    for (std::size_t i = next++; i < files.size(); i = next++) {
      BatchUnit& u = result.units[i];
      u.file = files[i];
      db::CalibrationRecord rec;
      rec.input = u.file;
      const auto tc = std::chrono::steady_clock::now();
      try {
        u.unit_id = batch_unit_id(u.file, args.unit_id_col, args.calibrate.delimiter);
        CalibrateArgs a = args.calibrate;
        a.input = u.file;
        a.unit_id = u.unit_id;
        // A ULog: its topic read into memory, the messages naming the log and
        // topic; with --topic every log is to be one.
        CalibrationLog log = read_calibration_input(a, args.topic, args.given);
        const CalibrateRun run = calibrate_log(std::move(log), a);
        io::check_model_finite(run.model, u.file);
        // A figure computed through a glitch is not a result to store as ok.
        if (const std::string why = implausible_figure(run); !why.empty())
          throw io::DataError(fmt::format("{}: {}", u.file, why));
        rec.model_json = io::model_to_json(run.model);
        rec.input_sha256 = run.model.provenance.input_sha256;
        rec.stability_after = run.stability_after;
        rec.stability_tau_s = run.stability_tau_s;
        u.k_hz_per_c = run.model.axis().thermometer.k_hz_per_c;
        u.warnings = run.warnings;
        if (!run.series() && !run.plateaus.warning.empty()) u.warnings.push_back(run.plateaus.warning);
        u.ok = true;
      } catch (const std::exception& e) {
        u.ok = false;
        u.error = one_line(e.what());
        rec.status = db::status_failed;
        rec.error = u.error;
        rec.model_json.clear();
      }
      u.calibration_s = seconds_since(tc);
      rec.unit_id = u.unit_id.empty() ? std::filesystem::path(u.file).stem().string() : u.unit_id;
      if (u.unit_id.empty()) u.unit_id = rec.unit_id;
      rec.calibration_s = u.calibration_s;
      {
        std::lock_guard<std::mutex> lock(queue_mutex);
        queue.emplace_back(i, std::move(rec));
      }
      queued.notify_one();
    }
  };
  const std::size_t n_threads = std::min<std::size_t>(static_cast<std::size_t>(args.jobs), files.size());
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < n_threads; ++t) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  result.calibrated_s = seconds_since(t0);
  {
    std::lock_guard<std::mutex> lock(queue_mutex);
    calibrations_done = true;
  }
  queued.notify_one();
  writer.join();
  result.wall_s = seconds_since(t0);
  return result;
}

}  // namespace

BatchResult run_batch(const BatchArgs& args, db::CalibrationStore& store, const BatchProgress& progress) {
  const std::vector<std::string> files = batch_inputs(args);
  refuse_shared_unit_ids(args, files);
  return run_batch_of(args, files, store, progress);
}

BatchCommandResult batch_command(const BatchArgs& args, const std::string& url,
                                 const std::function<void(std::size_t units)>& started, const BatchProgress& progress) {
  const std::vector<std::string> files = batch_inputs(args);  // usage errors before the database
  refuse_shared_unit_ids(args, files);
  auto store = db::open_store(url);
  if (started) started(files.size());
  BatchCommandResult r{run_batch_of(args, files, *store, progress), {}};
  r.summary = batch_summary(r.result, args.jobs, db::redact_url(url));
  return r;
}

}  // namespace resotherm::workflow
