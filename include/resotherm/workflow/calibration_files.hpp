#pragma once
// `calibrate --out MODEL [--report DIR]`: a chamber log read (calibration_log.hpp)
// is calibrated, the model written ("-" = stdout) and, with a report folder,
// its report (the chamber log is drawn when it is a time series read from a
// CSV file; a points table, stdin, a pipe or a ULog topic leave the model's
// points). An output that is the input, or a report path that is not a
// folder, is refused before any file changes.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/report.hpp"

namespace resotherm::workflow {

struct CalibrationFiles {
  std::string model_out;
  std::string report_dir;  // empty: no report
  std::string command;     // the report's reproducing command; empty: calibrate with --input, --out, --report
  std::function<void(const std::string& label, std::uint64_t done, std::uint64_t total)> progress;  // of the report
};

struct CalibrationWritten {
  CalibrateRun run;
  std::optional<ReportSummary> report;
  std::string summary;                // what calibrate prints: calibration_summary, where the model and report went
  std::vector<std::string> warnings;  // calibration_warnings
};

// Before the log is read: RequestError for an output that is `input` (the
// log's file), DataError for a report path that is not a folder.
void check_calibration_files(const std::string& input, const CalibrationFiles& files);

// calibrate_log(log, args), then the model and the report written.
CalibrationWritten calibrate_to_files(CalibrationLog log, const CalibrateArgs& args, const CalibrationFiles& files);

}  // namespace resotherm::workflow
