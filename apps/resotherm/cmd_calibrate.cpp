// resotherm calibrate: chamber log (or pre-averaged points) → MODEL.json and
// a readable summary (design §5).
#include <fmt/core.h>

#include <filesystem>
#include <memory>

#include "calibrate_run.hpp"
#include "command.hpp"
#include "finite_option.hpp"
#include "report_writer.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::app {

void add_calibrate_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "calibrate",
      "Fit the thermometer f = k·T + f0 and the bias q(T̂), T̂ = (f − f0)/k, from a chamber log.\n"
      "A time series is searched for temperature plateaus (chamber holding AND frequency settled);\n"
      "the settled tails are averaged. A table without a time column is read as pre-averaged\n"
      "points, one row per temperature.");
  auto args = std::make_shared<CalibrateArgs>();
  auto out = std::make_shared<std::string>();
  sub->add_option("--input", args->input, "Chamber log CSV ('-' = stdin)")->required();
  sub->add_option("--out", *out, "Model file to write (MODEL.json)")->required();
  sub->add_option("--time-col", args->time_col, "Time column, s")->capture_default_str();
  sub->add_option("--freq-col", args->freq_col, "Resonance frequency column, Hz")->capture_default_str();
  sub->add_option("--rate-col", args->rate_col, "Gyro rate column (its unit is the bias unit)")->capture_default_str();
  sub->add_option("--temp-col", args->temp_col, "Chamber (reference) temperature column, °C")->capture_default_str();
  sub->add_option("--bias-order", args->bias_order, "Bias polynomial order: auto (chosen from the data) or 1..7")
      ->capture_default_str();
  sub->add_flag("--points", args->points, "The input is a table of pre-averaged points (one row per temperature)");
  sub->add_option("--window-s", args->plateau.window_s, "Plateau detection: window for the slopes, s")
      ->capture_default_str()->check(finite_positive);
  sub->add_option("--settle-rate", args->plateau.max_temp_rate_c_per_min,
                  "Plateau detection: settled when |dT̂/dt| <= this, °C/min")
      ->capture_default_str()->check(finite_positive);
  sub->add_option("--min-settled-s", args->plateau.min_settled_s, "Plateau detection: shortest settled stretch, s")
      ->capture_default_str()->check(finite_non_negative);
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
      const CalibrateRun result = run_calibration(*args);
      io::write_model(*out, result.model);
      // With --out - the model goes to stdout, so the summary moves to stderr.
      fmt::print(*out == "-" ? stderr : stdout, "{}Model written to {}\n", calibration_summary(result),
                 *out == "-" ? "stdout" : *out);
      if (!report_dir->empty()) {
        ReportRequest req;
        req.model = result.model;
        req.model_path = *out == "-" ? "" : *out;
        // A time series read from a file is drawn too; a points table or
        // stdin or a pipe (read once) leaves the calibration points of the model.
        if (!result.points_table && std::filesystem::is_regular_file(args->input)) req.chamber_path = args->input;
        req.columns.time = args->time_col;
        req.columns.freq = args->freq_col;
        req.columns.rate = args->rate_col;
        req.columns.chamber_temp = args->temp_col;
        req.title = "resotherm calibration report";
        req.commands = {"resotherm calibrate --input " + args->input + " --out " + *out + " --report " + *report_dir};
        const auto summary = write_report(req, *report_dir);
        fmt::print(*out == "-" ? stderr : stdout, "Report written to {}\n", summary.index.string());
      }
      if (!result.plateaus.warning.empty())
        fmt::print(stderr, "resotherm calibrate: warning: {}\n", result.plateaus.warning);
      return exit_ok;
    };
  });
}

}  // namespace resotherm::app
