#pragma once
// The fleet report of a lot: DIR/index.html with histograms of
// k, f0 and each bias coefficient, the lot's bias curves q(T̂) overlaid
// with the out-of-family units highlighted, and a table of the units with
// links to each unit's own report where one exists. Built on the gnuplot
// figures and the HTML page of gnuplot_figure.hpp and html_report.hpp.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "resotherm/model/gyro_model.hpp"
#include "resotherm/report/gnuplot_figure.hpp"
#include "resotherm/report/html_report.hpp"

namespace resotherm::report {

struct FleetUnit {
  std::string unit_id;
  int version = 0;
  bool ok = true;
  std::string error;                    // failed units
  std::optional<model::GyroModel> model;
  std::vector<std::string> outlier_reasons;  // empty: in family
  std::string report_href;              // the unit's own report, relative to DIR (empty: none)
};

struct FleetReportRequest {
  std::string title = "resotherm fleet report";
  std::string subtitle;
  std::vector<FleetUnit> units;
  std::vector<std::pair<std::string, std::string>> facts;  // database, units, z threshold, ...
  std::vector<Table> tables;            // extra tables (the lot's distributions)
  std::vector<std::string> commands;
  std::string generator;
  RenderOptions render{};
};

struct FleetReportSummary {
  std::filesystem::path index;
  std::size_t figures = 0;
};

// The figures (nothing written): fleet_hist_<quantity> per quantity with
// at least two values, and fleet_bias.
std::vector<Figure> fleet_figures(const FleetReportRequest& request);

// Writes the figures and DIR/index.html (DIR created).
FleetReportSummary write_fleet_report(const FleetReportRequest& request, const std::filesystem::path& dir);

}  // namespace resotherm::report
