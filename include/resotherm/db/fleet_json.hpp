#pragma once
// The JSON documents of `resotherm db units --json` and `db stats --json`.
#include <nlohmann/json.hpp>
#include <vector>

#include "resotherm/db/calibration_record.hpp"
#include "resotherm/db/fleet_statistics.hpp"

namespace resotherm::db {

// One entry per record: unit_id, version, status, error, k_hz_per_c, f0_hz,
// bias_coefficients, rate_unit, stability_after (the calibration log's bias
// stability after compensation, rate_unit; null when unknown) and its
// stability_tau_s, date (the model's), recorded_at, station, input.
nlohmann::ordered_json units_json(const std::vector<CalibrationRecord>& records);
// {"units", "calibrated", "failed", "z_threshold", "quantities": [{quantity, unit, count, median,
//  robust_sd, min, min_unit_id, max, max_unit_id}], "outliers": [{unit_id, reason, quantity, value, robust_z}]}
nlohmann::ordered_json stats_json(const FleetStatistics& stats, const FleetOptions& options);

}  // namespace resotherm::db
