// resotherm report: figures (gnuplot SVG) and a self-contained HTML report of
// a model, its chamber log and a compensated run.
#include <fmt/core.h>

#include "command.hpp"
#include "delimiter_option.hpp"
#include "finite_option.hpp"
#include "progress_bar.hpp"
#include "typed_command.hpp"
#include "ulog_option.hpp"
#include "resotherm/workflow/fleet_report.hpp"
#include "resotherm/workflow/report.hpp"

namespace resotherm::app {

void add_report_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "report",
      "Write DIR/index.html: a self-contained HTML report (opens offline) with figures drawn by gnuplot\n"
      "(thermometer and bias fits with residuals, the run before and after compensation, Allan deviation\n"
      "with confidence bands and noise slopes, sensorless vs case sensor vs ideal where the run has them),\n"
      "the model, and stability and noise tables. The SVGs, their data and gnuplot scripts sit beside it.");
  sub->footer(
      "Example:\n"
      "  resotherm report --model model.json --chamber chamber.csv --run run.csv --out report\n"
      "  resotherm report --model model.json --run run.csv --limits limits.json --out report\n"
      "    with limits.json: {\"bias_stability_after\": {\"max\": 2}, \"k_hz_per_c\": {\"min\": 0.05, \"max\": 0.06}}\n"
      "  (then open report/index.html; restyle a figure: cd report && gnuplot adev.gp)\n"
      "  resotherm report --db sqlite:line.db --out fleet      (the lot: histograms, bias curves, outliers)");
  auto req = std::make_shared<workflow::ReportRequest>();
  auto fleet = std::make_shared<workflow::FleetReportArgs>();  // (--out goes to fleet->out_dir)
  auto* model = sub->add_option("--model", req->model_path, "MODEL.json from calibrate (required unless --db)");
  auto* db = sub->add_option("--db", fleet->db_url,
                             "Fleet report of a calibration database (sqlite:PATH or postgresql://...) instead of one "
                             "unit's --model, --chamber and --run");
  sub->add_option("--z", fleet->statistics.z_threshold, "Fleet report: out of family beyond this robust z")
      ->capture_default_str()->check(finite_positive);
  sub->add_option("--unit-reports", fleet->unit_reports,
                  "Fleet report: folder of the units' own reports, FOLDER/<unit>/index.html (default: --out)");
  db->excludes(model)
      ->excludes(sub->add_option("--chamber", req->chamber_path,
                                 "chamber log the model was calibrated on (thermometer and bias figures)"))
      ->excludes(sub->add_option("--run", req->run_path,
                                 "run to compensate and assess (time series, stability, Allan deviation)"));
  sub->add_option("--out", fleet->out_dir, "report folder (created if absent)")->required();
  CLI::Option* topic = add_topic_option(*sub, req->topic)->description(
      "With PX4 ULogs as --chamber or --run: the topic to read from each, NAME or NAME:INSTANCE (0 by default); "
      "`timestamp` (µs) is the time column");
  db->excludes(topic);
  sub->add_option("--time-col", req->columns.time, "time column, s")->capture_default_str();
  sub->add_option("--freq-col", req->columns.freq, "resonance frequency column, Hz")->capture_default_str();
  sub->add_option("--rate-col", req->columns.rate, "rate column")->capture_default_str();
  sub->add_option("--temp-col", req->columns.chamber_temp, "chamber temperature column of the chamber log, °C")
      ->capture_default_str();
  sub->add_option("--case-col", req->columns.case_temp, "case sensor column of the run, °C (default: case_temp_c if present)");
  sub->add_option("--true-temp-col", req->columns.true_temp, "true resonator temperature column of a simulated run, °C");
  sub->add_option("--true-bias-col", req->columns.true_bias, "true bias column of a simulated run");
  sub->add_option("--tau", req->tau_s, "τ of the averages and of bias stability, s")->capture_default_str()
      ->check(finite_positive);
  sub->add_option("--rate-unit", req->rate_unit, "unit of the rate column, for labels (default: the model's; °/h for *_dph)");
  add_delimiter_option(*sub, req->delimiter, "chamber log and run");
  sub->add_option("--title", req->title, "report title")->capture_default_str();
  sub->add_option("--stat", req->statistics,
                  "statistics on the stability figure, comma-separated (analysis names: adev, oadev, mdev, ...; "
                  "default oadev; noise terms and the table stay oadev)")
      ->delimiter(',');
  std::string quantities;
  for (const auto& q : workflow::limit_quantities()) quantities += std::string("\n    ") + q.name + ": " + q.meaning;
  sub->add_option("--limits", req->limits_path,
                  "JSON of acceptance limits, {\"QUANTITY\": {\"min\": V, \"max\": V}, ...}: a PASS/FAIL line per "
                  "quantity at the top of the report (exit status stays 0); with --db the fleet's limits (see db stats). "
                  "Quantities:" + quantities);
  on_run(sub, run, [sub, req, fleet] {
    req->commands = {typed_command(*sub)};
    req->progress = progress_reporter();
    req->time_col_given = sub->count("--time-col") > 0;  // (ULog logs: `timestamp` if not)
    fmt::print("{}", workflow::write_unit_or_fleet_report(*req, *fleet));
    return exit_ok;
  });
}

}  // namespace resotherm::app
