#pragma once
// The readable tables of `resotherm db` (units, history, stats): fixed-width
// columns, figures to 6 significant digits, "-" where unknown.
#include <string>
#include <vector>

#include "resotherm/db/calibration_record.hpp"
#include "resotherm/db/fleet_statistics.hpp"

namespace resotherm::workflow {

// Each unit's latest calibration: unit_id, version, status, k, f0, the bias
// coefficients, the stability after compensation with its unit and τ, the
// date; a failed unit's error on the line below.
std::string units_text(const std::vector<db::CalibrationRecord>& latest);
// One line per version: status, when, where, the input and its SHA-256.
std::string history_text(const std::vector<db::CalibrationRecord>& versions);
// The distributions and the outliers; `limits_file` named when given.
std::string stats_text(const db::FleetStatistics& stats, const db::FleetOptions& options,
                       const std::string& limits_file);

}  // namespace resotherm::workflow
