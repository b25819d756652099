// resotherm batch: calibrate every log of a folder into the calibration
// database, in parallel (issue 15). One line per unit on stdout, a
// progress bar on stderr when it is a terminal.
#include <fmt/core.h>

#include <charconv>
#include <cstdio>
#include <memory>

#include "bias_order_option.hpp"
#include "command.hpp"
#include "finite_option.hpp"
#include "progress_bar.hpp"
#include "delimiter_option.hpp"
#include "resotherm/db/calibration_store.hpp"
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
  auto bias_order = std::make_shared<std::string>("auto");
  workflow::CalibrateArgs& c = args->calibrate;
  sub->add_option("--input-dir", args->input_dir, "Folder of chamber logs")->required();
  sub->add_option("--pattern", args->pattern, "Which files (shell pattern on the name)")->capture_default_str();
  sub->add_option("--db", *url, "Calibration database: sqlite:PATH or postgresql://... (libpq URI)")->required();
  sub->add_option("--jobs", args->jobs, "Calibrations at once")->capture_default_str()->check(CLI::Range(1, 256));
  sub->add_option("--unit-id-col", args->unit_id_col, "Take the unit id from this column's first cell, not the file stem");
  // calibrate's options, for every unit.
  sub->add_option("--time-col", c.time_col, "Time column, s")->capture_default_str();
  sub->add_option("--freq-col", c.freq_col, "Resonance frequency column(s), Hz")->capture_default_str();
  sub->add_option("--rate-col", c.rate_col, "Gyro rate column(s)")->capture_default_str();
  sub->add_option("--temp-col", c.temp_col, "Chamber (reference) temperature column, °C")->capture_default_str();
  sub->add_option("--bias-order", *bias_order, "Bias polynomial order: auto or 1..7 (a lot compares best with one order)")
      ->capture_default_str();
  sub->add_option("--method", c.method, "auto, plateaus or ramp")->capture_default_str();
  sub->add_option("--sensor-col", c.sensor_col, "Temperature column (°C) as the thermometer");
  sub->add_flag("--no-reference", c.no_reference, "No temperature reference: the bias against f − f_ref");
  sub->add_option("--ref-rate-col", c.ref_rate_col, "Rate-table reference rate column: also fit SF(T)");
  sub->add_option("--rate-unit", c.rate_unit, "Unit of the rate column(s): dph, dps, radps, mdps");
  sub->add_flag("--strict", c.strict, "Warnings are errors (the unit fails)");
  sub->add_flag("--points", c.points, "The inputs are tables of pre-averaged points");
  add_delimiter_option(*sub, c.delimiter, "Input");
  sub->add_option("--window-s", c.plateau.window_s, "Plateau detection: window for the slopes, s")
      ->capture_default_str()->check(finite_positive);
  sub->add_option("--settle-rate", c.plateau.max_temp_rate_c_per_min, "Plateau detection: settled when |dT̂/dt| <= this, °C/min")
      ->capture_default_str()->check(finite_positive);
  sub->add_option("--min-settled-s", c.plateau.min_settled_s, "Plateau detection: shortest settled stretch, s")
      ->capture_default_str()->check(finite_non_negative);
  sub->footer(
      "Examples:\n"
      "  resotherm simulate --scenario paper-chamber --lot 30 --out lot/\n"
      "  resotherm batch --input-dir lot --db sqlite:line.db --jobs 2 --bias-order 2\n"
      "  resotherm batch --input-dir /data/lot7 --db 'postgresql:///calib?host=/run/postgresql' --jobs 4\n"
      "  resotherm db --db sqlite:line.db stats");
  sub->callback([&run, args, url, bias_order] {
    run = [args, url, bias_order] {
      args->calibrate.bias_order = parse_bias_order(*bias_order);
      const std::vector<std::string> files = workflow::batch_inputs(*args);  // usage errors before the database
      auto store = db::open_store(*url);
      const bool bar = ProgressBar::stderr_is_terminal();
      const auto start = std::chrono::steady_clock::now();
      auto draw_bar = [&](std::size_t done, std::size_t total) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::string line = ProgressBar::format("batch", done, total, elapsed, "B");
        line = line.substr(0, line.find('%') + 1);  // label, bar and per cent: the byte rate means nothing here
        fmt::print(stderr, "\r{}  {}/{} units\x1b[K", line, done, total);
        std::fflush(stderr);
      };
      if (bar) draw_bar(0, files.size());
      const workflow::BatchResult result = workflow::run_batch(
          *args, *store, [&](const workflow::BatchUnit& u, std::size_t done, std::size_t total) {
            if (bar) fmt::print(stderr, "\r\x1b[K");
            fmt::print("{}", workflow::batch_unit_line(u));
            for (const auto& w : u.warnings) fmt::print(stderr, "resotherm batch: {}: warning: {}\n", u.unit_id, w);
            std::fflush(stdout);
            if (bar) draw_bar(done, total);
          });
      if (bar) fmt::print(stderr, "\r\x1b[K");
      const std::size_t failed = result.failed();
      fmt::print("{}", workflow::batch_summary(result, args->jobs, db::redact_url(*url)));
      if (failed) fmt::print(stderr, "resotherm batch: {} of {} units failed\n", failed, result.units.size());
      return failed ? exit_data : exit_ok;
    };
  });
}

}  // namespace resotherm::app
