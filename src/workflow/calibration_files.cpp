#include "resotherm/workflow/calibration_files.hpp"

#include <fmt/core.h>

#include <filesystem>

#include "resotherm/io/model_json.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/io/staging_directory.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/calibration_summary.hpp"

namespace resotherm::workflow {

namespace {

ReportRequest calibration_report_request(const CalibrateRun& run, const CalibrationFiles& files) {
  const CalibrateArgs& a = run.args;
  ReportRequest req;
  req.model = run.model;
  req.model_path = files.model_out == "-" ? "" : files.model_out;
  // The log drawn again only when it is a CSV file (the report reads CSV).
  if (!run.points_table && run.source.name == a.input && std::filesystem::is_regular_file(a.input))
    req.chamber_path = a.input;
  req.delimiter = a.delimiter;
  req.columns.time = a.time_col;
  req.columns.freq = a.freq_col;
  req.columns.rate = a.rate_col;
  req.columns.chamber_temp = a.temp_col;
  req.title = "resotherm calibration report";
  req.commands = {!files.command.empty() ? files.command
                                         : "resotherm calibrate --input " + text::shell_word(a.input) + " --out " +
                                               text::shell_word(files.model_out) + " --report " + text::shell_word(files.report_dir)};
  req.progress = files.progress;
  return req;
}

}  // namespace

void check_calibration_files(const std::string& input, const CalibrationFiles& files) {
  io::check_output_not_input(files.model_out, {input});
  if (!files.report_dir.empty()) io::check_output_folder(files.report_dir);  // before the model is written
}

CalibrationWritten calibrate_to_files(CalibrationLog log, const CalibrateArgs& args, const CalibrationFiles& files) {
  check_calibration_files(args.input, files);
  CalibrationWritten w{calibrate_log(std::move(log), args), std::nullopt, {}, {}};
  io::write_model(files.model_out, w.run.model);
  if (!files.report_dir.empty()) w.report = write_report(calibration_report_request(w.run, files), files.report_dir);
  w.summary = calibration_summary(w.run) +
              fmt::format("Model written to {}\n", files.model_out == "-" ? "stdout" : files.model_out);
  if (w.report) w.summary += fmt::format("Report written to {}\n", w.report->index.string());
  w.warnings = calibration_warnings(w.run);
  return w;
}

}  // namespace resotherm::workflow
