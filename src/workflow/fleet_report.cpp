#include "resotherm/workflow/fleet_report.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <string>
#include <utility>

#include "resotherm/db/calibration_store.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/limits_file.hpp"
#include "resotherm/io/staging_directory.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/version.hpp"
#include "resotherm/workflow/report.hpp"

namespace resotherm::workflow {

report::FleetReportSummary write_fleet_report(FleetReportArgs args) {
  namespace fs = std::filesystem;
  io::check_output_folder(args.out_dir);
  if (!args.limits_path.empty()) args.statistics.limits = io::read_limits(args.limits_path);
  if (args.commands.empty())
    args.commands = {"resotherm report --db " + text::shell_word(db::redact_url(args.db_url)) + " --out " +
                     text::shell_word(args.out_dir)};
  auto store = db::open_store(args.db_url, db::OpenMode::existing);
  const auto latest = store->latest();
  const db::FleetStatistics stats = db::fleet_statistics(latest, args.statistics);
  const fs::path out(args.out_dir);
  const fs::path reports = args.unit_reports.empty() ? out : fs::path(args.unit_reports);
  // Both absolute: --out may not exist yet, and fs::relative of a path
  // that does not exist against one that does is empty.
  std::error_code ec;
  const fs::path out_abs = fs::weakly_canonical(fs::absolute(out, ec), ec);
  report::FleetReportRequest req;
  req.subtitle = fmt::format("{} units: {} calibrated, {} failed, {} out of family", stats.units, stats.calibrated,
                             stats.failed, stats.outlier_units().size());
  for (const auto& r : latest) {
    report::FleetUnit u;
    u.unit_id = r.unit_id;
    u.version = r.version;
    u.ok = r.ok() && !r.model_json.empty();
    u.error = r.error;
    if (u.ok) try {
        u.model = io::model_from_json(r.model_json, r.unit_id);
      } catch (const io::DataError& e) {  // one unreadable row does not hide the lot
        u.ok = false;
        u.error = std::string("stored model unreadable: ") + e.what();
      }
    for (const auto& o : stats.outliers)
      if (o.unit_id == r.unit_id) u.outlier_reasons.push_back(o.reason);
    // A link only for an id that is a file name (a hand-made database may
    // hold "..", "a/b"), its path parts percent-encoded: an id is text in
    // the link, never a scheme ("javascript:"), a host or a fragment.
    const fs::path own = reports / r.unit_id / "index.html";
    if (!db::unit_id_problem(r.unit_id) && fs::is_regular_file(own, ec)) {
      const fs::path rel = fs::weakly_canonical(fs::absolute(own, ec), ec).lexically_relative(out_abs);
      if (!ec && !rel.empty()) u.report_href = text::url_path(rel.generic_string());
    }
    req.units.push_back(std::move(u));
  }
  req.facts = {{"database", db::redact_url(args.db_url)},
               {"engine", store->engine()},
               {"units", std::to_string(stats.units)},
               {"out of family", fmt::format("|robust z| > {:g} (robust z = (x − median)/(1.4826·MAD)){}",
                                             args.statistics.z_threshold,
                                             args.statistics.limits.empty() ? "" : ", or outside the limits")}};
  report::Table dist;
  dist.caption = "The lot's distributions (latest successful calibration of each unit)";
  dist.header = {"quantity", "n", "median", "robust SD (1.4826·MAD)", "min (unit)", "max (unit)", "unit"};
  for (const auto& d : stats.quantities)
    dist.rows.push_back({d.quantity, std::to_string(d.count), fmt::format("{:.6g}", d.median),
                         fmt::format("{:.3g}", d.robust_sd), fmt::format("{:.6g} ({})", d.min, d.min_unit_id),
                         fmt::format("{:.6g} ({})", d.max, d.max_unit_id), d.unit});
  req.tables.push_back(dist);
  req.commands = args.commands;
  req.generator = std::string("resotherm ") + resotherm::version;
  // Staged, as the unit report: the set appears whole, and not over the
  // database or the limits file.
  io::StagingDirectory staging(out, "index.html");
  report::FleetReportSummary summary = report::write_fleet_report(req, staging.dir());
  std::vector<std::string> inputs = db::database_files(args.db_url);
  inputs.push_back(args.limits_path);
  staging.commit(inputs);
  summary.index = out / "index.html";
  return summary;
}

std::string write_unit_or_fleet_report(const ReportRequest& unit, FleetReportArgs fleet) {
  if (fleet.db_url.empty()) return report_summary_text(write_report(unit, fleet.out_dir));
  fleet.limits_path = unit.limits_path;
  const report::FleetReportSummary summary = write_fleet_report(std::move(fleet));
  return fmt::format("report: {} (fleet, {} figures)\n", summary.index.string(), summary.figures);
}

}  // namespace resotherm::workflow
