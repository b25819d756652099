// resotherm batch: calibrate every log of a folder into the calibration
// database, in parallel. One line per unit on stdout, a
// progress bar on stderr when it is a terminal.
#include <fmt/core.h>

#include <cstdio>
#include <memory>
#include <optional>

#include "calibration_options.hpp"
#include "command.hpp"
#include "progress_bar.hpp"
#include "resotherm/text/escape.hpp"
#include "ulog_option.hpp"
#include "resotherm/workflow/batch.hpp"

namespace resotherm::app {

void add_batch_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "batch",
      "Calibrate every log of a folder (a lot, one log per unit) in parallel and store each unit's model,\n"
      "or its error, in the calibration database. The unit id is the file stem (or --unit-id-col).\n"
      "A failed unit does not stop the others; exit 0 when all succeeded, 1 when any failed.");
  auto args = std::make_shared<workflow::BatchArgs>();
  auto url = std::make_shared<std::string>();
  sub->add_option("--input-dir", args->input_dir, "Folder of chamber logs")->required();
  sub->add_option("--pattern", args->pattern, "Which files (shell pattern on the name)")->capture_default_str();
  sub->add_option("--db", *url, "Calibration database: sqlite:PATH or postgresql://... (libpq URI)")->required();
  sub->add_option("--jobs", args->jobs, "Calibrations at once")->capture_default_str()->check(CLI::Range(1, 256));
  sub->add_option("--unit-id-col", args->unit_id_col, "Take the unit id from this column's first cell, not the file stem");
  add_calibration_options(*sub, args->calibrate);  // for every unit
  sub->add_option("--topic", args->topic,
                  "For the logs that are PX4 ULogs (--pattern '*.ulg'): the topic to calibrate, NAME or NAME:INSTANCE; "
                  "`timestamp` (µs) is then the time column, and the unit id the file stem");
  sub->footer(
      "Examples:\n"
      "  resotherm simulate --scenario paper-chamber --lot 30 --out lot/\n"
      "  resotherm batch --input-dir lot --db sqlite:line.db --jobs 2 --bias-order 2\n"
      "  resotherm batch --input-dir /data/lot7 --db 'postgresql:///calib?host=/run/postgresql' --jobs 4\n"
      "  resotherm batch --input-dir warmups --pattern '*.ulg' --topic sensor_gyro --sensor-col temperature "
      "--rate-col x,y,z --db sqlite:line.db\n"
      "  resotherm db --db sqlite:line.db stats");
  on_run(sub, run, [sub, args, url] {
    // With a ULog topic: `timestamp`, µs and PX4's rad/s for the options not given.
    args->given = {.time_col = sub->count("--time-col") > 0,
                   .time_unit = sub->count("--time-unit") > 0,
                   .rate_unit = sub->count("--rate-unit") > 0};
    std::optional<ProgressBar> bar;
    const auto r = workflow::batch_command(
        *args, *url,
        [&](std::size_t units) {
          bar.emplace("batch", units, "units", 0.0);
          bar->draw(0);
        },
        [&](const workflow::BatchUnit& u, std::size_t done, std::size_t) {
          bar->clear();
          fmt::print("{}", workflow::batch_unit_line(u));
          for (const auto& w : u.warnings)
            fmt::print(stderr, "resotherm batch: {}: warning: {}\n", text::terminal(u.unit_id), text::terminal(w));
          std::fflush(stdout);
          bar->draw(done);
        });
    bar.reset();  // cleared before the summary
    const std::size_t failed = r.result.failed();
    fmt::print("{}", r.summary);
    if (failed) fmt::print(stderr, "resotherm batch: {} of {} units failed\n", failed, r.result.units.size());
    return failed ? exit_data : exit_ok;
  });
}

}  // namespace resotherm::app
