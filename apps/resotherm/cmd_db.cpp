// resotherm db: the calibration database (issue 15): units, a unit's model
// and history, the lot's statistics and outliers, import and export of
// MODEL.json files.
#include <fmt/core.h>

#include <memory>

#include "command.hpp"
#include "resotherm/db/calibration_store.hpp"
#include "resotherm/db/fleet_json.hpp"
#include "resotherm/db/fleet_statistics.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/workflow/db_models.hpp"
#include "resotherm/workflow/db_text.hpp"

namespace resotherm::app {

namespace {

struct DbOptions {
  std::string url;
  bool json = false;
  std::string unit;
  int version = 0;
  std::string out;
  double z_threshold = 3.5;
  std::string limits;
  std::vector<std::string> files;
  bool all_versions = false;
};

std::string dump(const nlohmann::ordered_json& j) {
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

int print_units(const DbOptions& o) {
  const auto records = db::open_store(o.url)->latest();
  fmt::print("{}", o.json ? dump(db::units_json(records)) : workflow::units_text(records));
  return exit_ok;
}

int write_unit_model(const DbOptions& o) {
  const auto r = workflow::stored_model(*db::open_store(o.url), o.url, o.unit, o.version);
  io::write_text_file(o.out, r.model_json);  // the document as stored, byte for byte
  if (o.out != "-") fmt::print("unit {} version {} -> {}\n", o.unit, r.version, o.out);
  return exit_ok;
}

int print_history(const DbOptions& o) {
  const auto all = db::open_store(o.url)->history(o.unit);
  if (all.empty()) throw io::DataError(fmt::format("{}: no unit {}", db::redact_url(o.url), o.unit));
  fmt::print("{}", o.json ? dump(db::units_json(all)) : workflow::history_text(all));
  return exit_ok;
}

int print_stats(const DbOptions& o) {
  db::FleetOptions fo;
  fo.z_threshold = o.z_threshold;
  if (!o.limits.empty()) fo.limits = db::read_limits(o.limits);
  const db::FleetStatistics s = db::fleet_statistics(db::open_store(o.url)->latest(), fo);
  fmt::print("{}", o.json ? dump(db::stats_json(s, fo)) : workflow::stats_text(s, fo, o.limits));
  return exit_ok;
}

int import_models(const DbOptions& o) {
  const auto records = workflow::import_records(o.files, o.unit);  // every file read first: a bad one stores nothing
  auto store = db::open_store(o.url);
  for (std::size_t i = 0; i < records.size(); ++i)
    fmt::print("{} -> unit {} version {}\n", o.files[i], records[i].unit_id, store->add(records[i]));
  return exit_ok;
}

int export_models(const DbOptions& o) {
  const std::size_t n = workflow::export_models(*db::open_store(o.url), o.out, o.all_versions);
  fmt::print("{} models -> {}\n", n, o.out);
  return exit_ok;
}

}  // namespace

void add_db_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<DbOptions>();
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
  units->callback([&run, o] { run = [o] { return print_units(*o); }; });

  auto* model = sub->add_subcommand("model", "Write a unit's model (MODEL.json, as stored) for compensate/export");
  model->add_option("--unit", o->unit, "Unit id")->required();
  model->add_option("--version", o->version, "Version (default: the latest)")->check(CLI::PositiveNumber);
  model->add_option("--out", o->out, "Model file to write ('-' = stdout)")->required();
  model->footer("Example:\n  resotherm db --db sqlite:line.db model --unit U007 --out U007.json\n"
                "  resotherm compensate --model U007.json --input run.csv --out run_comp.csv");
  model->callback([&run, o] { run = [o] { return write_unit_model(*o); }; });

  auto* history = sub->add_subcommand("history", "Every calibration of one unit, oldest first");
  history->add_option("--unit", o->unit, "Unit id")->required();
  history->add_flag("--json", o->json, "JSON on stdout");
  history->footer("Example:\n  resotherm db --db sqlite:line.db history --unit U007");
  history->callback([&run, o] { run = [o] { return print_history(*o); }; });

  auto* stats = sub->add_subcommand(
      "stats", "The lot's distributions (median, robust spread 1.4826·MAD, min, max) and its outliers");
  stats->add_flag("--json", o->json, "JSON on stdout");
  stats->add_option("--z", o->z_threshold, "Out of family beyond this robust z")->capture_default_str()->check(
      CLI::PositiveNumber);
  stats->add_option("--limits", o->limits,
                    "JSON limits, e.g. {\"k_hz_per_c\": {\"min\": 0.05, \"max\": 0.058}}: outside is out of family");
  stats->footer("Example:\n  resotherm db --db sqlite:line.db stats --json --limits limits.json");
  stats->callback([&run, o] { run = [o] { return print_stats(*o); }; });

  auto* import = sub->add_subcommand("import", "Store MODEL.json files (unit id from the model, --unit or the file stem)");
  import->add_option("files", o->files, "MODEL.json files")->required();
  import->add_option("--unit", o->unit, "Unit id for a single file");
  import->footer("Example:\n  resotherm db --db sqlite:line.db import U007.json");
  import->callback([&run, o] { run = [o] { return import_models(*o); }; });

  auto* exp = sub->add_subcommand("export", "Write each unit's latest model to DIR/<unit>.json");
  exp->add_option("--out", o->out, "Folder")->required();
  exp->add_flag("--all-versions", o->all_versions, "Every successful version, as DIR/<unit>-v<N>.json");
  exp->footer("Example:\n  resotherm db --db sqlite:line.db export --out models/");
  exp->callback([&run, o] { run = [o] { return export_models(*o); }; });
  for (auto* s : {units, model, history, stats, import, exp}) s->fallthrough();
}

}  // namespace resotherm::app
