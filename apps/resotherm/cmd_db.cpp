// resotherm db: the calibration database: units, a unit's model
// and history, the lot's statistics and outliers, import and export of
// MODEL.json files.
#include <fmt/core.h>

#include <limits>
#include <memory>

#include "command.hpp"
#include "finite_option.hpp"
#include "resotherm/workflow/db_request.hpp"

namespace resotherm::app {

namespace {

// Sets `run` to print what `job` returns, when `sub` is the one chosen.
void runs(CLI::App* sub, Runner& run, std::shared_ptr<workflow::DbRequest> o,
          std::string (*job)(const workflow::DbRequest&)) {
  on_run(sub, run, [o, job] {
    fmt::print("{}", job(*o));
    return exit_ok;
  });
}

}  // namespace

void add_db_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<workflow::DbRequest>();
  auto* sub = app.add_subcommand("db", "The calibration database: units, models, history, the lot's statistics");
  sub->add_option("--db", o->url, "Calibration database: sqlite:PATH or postgresql://... (libpq URI)")->required();
  sub->require_subcommand(1);
  sub->footer(
      "Examples:\n"
      "  resotherm db --db sqlite:line.db units\n"
      "  resotherm db --db sqlite:line.db model --unit U007 --out U007.json\n"
      "  resotherm db --db sqlite:line.db history --unit U007\n"
      "  resotherm db --db sqlite:line.db stats --limits limits.json\n"
      "  resotherm db --db 'postgresql:///calib?host=/run/postgresql' units --json\n"
      "  resotherm db --db sqlite:line.db import old/*.json\n"
      "  resotherm db --db sqlite:line.db export --out models/");

  auto* units = sub->add_subcommand("units", "Each unit's latest calibration: status, k, f0, bias coefficients, date");
  units->add_flag("--json", o->json, "JSON on stdout");
  units->footer("Example:\n  resotherm db --db sqlite:line.db units --json");
  runs(units, run, o, workflow::db_units);

  auto* model = sub->add_subcommand("model", "Write a unit's model (MODEL.json, as stored) for compensate/export");
  model->add_option("--unit", o->unit, "Unit id")->required();
  model->add_option("--version", o->version, "Version (default: the latest)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  model->add_option("--out", o->out, "Model file to write ('-' = stdout)")->required();
  model->footer("Example:\n  resotherm db --db sqlite:line.db model --unit U007 --out U007.json\n"
                "  resotherm compensate --model U007.json --input run.csv --out run_comp.csv");
  runs(model, run, o, workflow::db_model);

  auto* history = sub->add_subcommand("history", "Every calibration of one unit, oldest first");
  history->add_option("--unit", o->unit, "Unit id")->required();
  history->add_flag("--json", o->json, "JSON on stdout");
  history->footer("Example:\n  resotherm db --db sqlite:line.db history --unit U007");
  runs(history, run, o, workflow::db_history);

  auto* stats = sub->add_subcommand(
      "stats", "The lot's distributions (median, robust spread 1.4826·MAD, min, max) and its outliers");
  stats->add_flag("--json", o->json, "JSON on stdout");
  stats->add_option("--z", o->z_threshold, "Out of family beyond this robust z")->capture_default_str()->check(
      finite_positive);
  stats->add_option("--limits", o->limits,
                    "JSON limits, e.g. {\"k_hz_per_c\": {\"min\": 0.05, \"max\": 0.058}}: outside is out of family");
  stats->footer("Example:\n  resotherm db --db sqlite:line.db stats --json --limits limits.json");
  runs(stats, run, o, workflow::db_stats);

  auto* import = sub->add_subcommand("import", "Store MODEL.json files (unit id from the model, --unit or the file stem)");
  import->add_option("files", o->files, "MODEL.json files")->required();
  import->add_option("--unit", o->unit, "Unit id for a single file");
  import->footer("Example:\n  resotherm db --db sqlite:line.db import U007.json");
  on_run(import, run, [o] {
    workflow::db_import(*o, [](const std::string& line) { fmt::print("{}", line); });
    return exit_ok;
  });

  auto* exp = sub->add_subcommand("export", "Write each unit's latest model to DIR/<unit>.json");
  exp->add_option("--out", o->out, "Folder")->required();
  exp->add_flag("--all-versions", o->all_versions, "Every successful version, as DIR/<unit>-v<N>.json");
  exp->footer("Example:\n  resotherm db --db sqlite:line.db export --out models/");
  runs(exp, run, o, workflow::db_export);
  for (auto* s : {units, model, history, stats, import, exp}) s->fallthrough();
}

}  // namespace resotherm::app
