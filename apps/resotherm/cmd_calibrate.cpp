// resotherm calibrate: chamber log (or pre-averaged points) → MODEL.json and
// a readable summary (design §5).
#include <fmt/core.h>

#include <filesystem>
#include <memory>

#include "calibration_options.hpp"
#include "command.hpp"
#include "progress_bar.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/report.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::app {

void add_calibrate_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "calibrate",
      "Fit the thermometer f = k·T + f0 and the bias q(T̂), T̂ = (f − f0)/k, from a chamber log.\n"
      "A time series is searched for temperature plateaus (chamber holding AND frequency settled);\n"
      "the settled tails are averaged. A table without a time column is read as pre-averaged\n"
      "points, one row per temperature.");
  auto args = std::make_shared<workflow::CalibrateArgs>();
  auto out = std::make_shared<std::string>();
  sub->add_option("--input", args->input, "Chamber log CSV ('-' = stdin)")->required();
  sub->add_option("--out", *out, "Model file to write (MODEL.json)")->required();
  add_calibration_options(*sub, *args);
  sub->add_option("--unit-id", args->unit_id, "Serial number or name of the unit, recorded in the model");
  auto report_dir = std::make_shared<std::string>();
  sub->add_option("--report", *report_dir,
                  "Also write an HTML report with the thermometer and bias figures to this folder (DIR/index.html)");
  sub->footer(
      "Example:\n"
      "  resotherm calibrate --input chamber.csv --out model.json\n"
      "  resotherm calibrate --input chamber.csv --out model.json --report calib-report\n"
      "  resotherm calibrate --input points.csv --out model.json --bias-order 2 --rate-col bias_dph");
  sub->callback([&run, args, out, report_dir] {
    run = [args, out, report_dir] {
      io::check_output_not_input(*out, {args->input});
      // Checked before the model is written: a failure must leave every file as it was.
      if (!report_dir->empty() && std::filesystem::exists(*report_dir) && !std::filesystem::is_directory(*report_dir))
        throw io::DataError(*report_dir + ": cannot write the report: not a folder");
      const workflow::CalibrateRun result = workflow::run_calibration(*args);
      io::write_model(*out, result.model);
      // With --out - the model goes to stdout, so the summary moves to stderr.
      fmt::print(*out == "-" ? stderr : stdout, "{}Model written to {}\n", workflow::calibration_summary(result),
                 *out == "-" ? "stdout" : *out);
      if (!report_dir->empty()) {
        workflow::ReportRequest req = workflow::calibration_report_request(result, *out, *report_dir);
        req.progress = progress_reporter();
        const auto summary = workflow::write_report(req, *report_dir);
        fmt::print(*out == "-" ? stderr : stdout, "Report written to {}\n", summary.index.string());
      }
      for (const auto& w : workflow::calibration_warnings(result)) fmt::print(stderr, "resotherm calibrate: warning: {}\n", w);
      return exit_ok;
    };
  });
}

}  // namespace resotherm::app
