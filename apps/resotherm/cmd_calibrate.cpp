// resotherm calibrate: chamber log (or pre-averaged points) → MODEL.json and
// a readable summary (docs/cli-contract.md).
#include <fmt/core.h>

#include <cstdio>
#include <memory>

#include "calibration_options.hpp"
#include "command.hpp"
#include "progress_bar.hpp"
#include "typed_command.hpp"
#include "ulog_option.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/calibration_files.hpp"
#include "resotherm/workflow/calibration_input.hpp"

namespace resotherm::app {

void add_calibrate_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "calibrate",
      "Fit the thermometer f = k·T + f0 and the bias q(T̂), T̂ = (f − f0)/k, from a chamber log.\n"
      "A time series is searched for temperature plateaus (chamber holding AND frequency settled);\n"
      "the settled tails are averaged. A table without a time column is read as pre-averaged\n"
      "points, one row per temperature.");
  auto args = std::make_shared<workflow::CalibrateArgs>();
  auto files = std::make_shared<workflow::CalibrationFiles>();
  auto topic = std::make_shared<std::string>();
  sub->add_option("--input", args->input, "Chamber log CSV ('-' = stdin) or PX4 ULog (with --topic)")->required();
  add_topic_option(*sub, *topic);
  sub->add_option("--out", files->model_out, "Model file to write (MODEL.json)")->required();
  add_calibration_options(*sub, *args);
  sub->add_option("--unit-id", args->unit_id, "Serial number or name of the unit, recorded in the model");
  sub->add_option("--report", files->report_dir,
                  "Also write an HTML report with the thermometer and bias figures to this folder (DIR/index.html)");
  sub->footer(
      "Example:\n"
      "  resotherm calibrate --input chamber.csv --out model.json\n"
      "  resotherm calibrate --input chamber.csv --out model.json --report calib-report\n"
      "  resotherm calibrate --input points.csv --out model.json --bias-order 2 --rate-col bias_dph\n"
      "  resotherm calibrate --input warmup.ulg --topic sensor_gyro --sensor-col temperature --rate-col x,y,z "
      "--out model.json");
  on_run(sub, run, [sub, args, files, topic] {
    files->progress = progress_reporter();
    files->command = typed_command(*sub);
    workflow::check_calibration_files(args->input, *files);
    workflow::CalibrationLog log = workflow::read_calibration_input(
        *args, *topic,
        {.time_col = sub->count("--time-col") > 0,
         .time_unit = sub->count("--time-unit") > 0,
         .rate_unit = sub->count("--rate-unit") > 0});
    const auto w = workflow::calibrate_to_files(std::move(log), *args, *files);
    // With --out - the model goes to stdout, so the summary moves to stderr.
    fmt::print(files->model_out == "-" ? stderr : stdout, "{}", w.summary);
    for (const auto& m : w.run.notes) fmt::print(stderr, "resotherm calibrate: note: {}\n", text::terminal(m));
    for (const auto& m : w.warnings) fmt::print(stderr, "resotherm calibrate: warning: {}\n", text::terminal(m));
    return exit_ok;
  });
}

}  // namespace resotherm::app
