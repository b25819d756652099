#pragma once
// `resotherm batch`: every log of a folder calibrated in parallel
// (read_calibration_input and calibrate_log per file) and stored in the calibration database, one
// record per unit; a unit that fails is stored as failed with its error and
// never stops the others.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "resotherm/db/calibration_store.hpp"
#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/topic_option.hpp"

namespace resotherm::workflow {

struct BatchArgs {
  std::string input_dir;
  std::string pattern = "*.csv";  // fnmatch(3) on the file name
  int jobs = 1;                   // calibrations at once
  CalibrateArgs calibrate{};      // options for every unit; input and unit_id are set per file
  std::string unit_id_col;        // non-empty: the unit id is this column's first cell, else the file stem
  std::string topic;              // a PX4 ULog's topic NAME[:INSTANCE], for the logs that are ULogs
  UlogOptionsGiven given;         // which of calibrate's options a ULog gives defaults for the user set
};

struct BatchUnit {
  std::string file;               // path of the log
  std::string unit_id;
  bool ok = false;
  bool stored = false;            // the record reached the database
  std::string error;              // one line, when !ok
  int version = 0;                // given by the store
  double calibration_s = 0.0;     // reading, calibrate_log and the model document, s
  double store_s = 0.0;           // the database write, s
  double k_hz_per_c = 0.0;
  std::vector<std::string> warnings;
};

struct BatchResult {
  std::vector<BatchUnit> units;   // in file-name order
  double wall_s = 0.0;
  double calibrated_s = 0.0;      // when the last calibration ended; then wall_s − calibrated_s writing the rest
  std::size_t failed() const;
};

// The logs `args` selects, sorted by name. RequestError when the folder is
// missing or holds none.
std::vector<std::string> batch_inputs(const BatchArgs& args);

// Called once per finished unit, once it is stored (from one thread).
using BatchProgress = std::function<void(const BatchUnit& unit, std::size_t done, std::size_t total)>;

// Calibrates and stores every input. Writes go through `store` one at a
// time (a store is one connection), from one writer thread that overlaps
// them with the calibrations.
BatchResult run_batch(const BatchArgs& args, db::CalibrationStore& store, const BatchProgress& progress = {});

// `resotherm batch` after its options: the inputs (a usage error before the
// database is opened), the database, the run; `started` is told how many
// units there are before the first begins. `summary` is batch_summary's.
struct BatchCommandResult {
  BatchResult result;
  std::string summary;
};
BatchCommandResult batch_command(const BatchArgs& args, const std::string& url,
                                 const std::function<void(std::size_t units)>& started, const BatchProgress& progress);

// What batch prints: one line per unit (status, version, k, time, file or
// error), and the lot's summary (counts, wall time, the database's share).
std::string batch_unit_line(const BatchUnit& unit);
std::string batch_summary(const BatchResult& result, int jobs, const std::string& redacted_url);

// The unit id of a log: its stem, or with `unit_id_col` the first data
// cell of that column, read as calibrate reads the log (io::CsvReader with
// `delimiter`, a --delimiter text: "" detected). io::DataError naming
// file:line:column when the column is absent or the cell empty.
std::string batch_unit_id(const std::string& path, const std::string& unit_id_col, const std::string& delimiter = "");

}  // namespace resotherm::workflow
