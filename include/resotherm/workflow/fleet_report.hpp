#pragma once
// `resotherm report --db URL --out DIR`: the fleet report of every unit in
// a calibration database (report/fleet_report.hpp), with the lot's
// statistics and outliers (db/fleet_statistics.hpp).
#include <string>
#include <vector>

#include "resotherm/db/fleet_statistics.hpp"
#include "resotherm/report/fleet_report.hpp"

namespace resotherm::workflow {

struct FleetReportArgs {
  std::string db_url;
  std::string out_dir;
  db::FleetOptions statistics{};
  // Where the units' own reports are: FOLDER/<unit_id>/index.html (default:
  // inside out_dir). Linked from the table when present.
  std::string unit_reports;
  std::vector<std::string> commands;  // that reproduce the report (default: `resotherm report --db URL --out DIR`)
  std::string limits_path;            // JSON limits (db::read_limits) for the statistics, "" none
};

// Reads the database (and the limits file), writes out_dir/index.html.
report::FleetReportSummary write_fleet_report(FleetReportArgs args);

struct ReportRequest;  // report.hpp

// `resotherm report`: the fleet report when fleet.db_url is set (with the
// unit request's limits file), else write_report(unit, fleet.out_dir). Returns
// the lines to print.
std::string write_unit_or_fleet_report(const ReportRequest& unit, FleetReportArgs fleet);

}  // namespace resotherm::workflow
