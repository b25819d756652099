#pragma once
// MODEL.json files into and out of the calibration database: what `db
// import`, `db export` and `db model` run.
#include <cstddef>
#include <string>
#include <vector>

#include "resotherm/db/calibration_store.hpp"

namespace resotherm::workflow {

// One record per MODEL.json file, every file read (and checked) first so
// that a bad one stores nothing. The unit id: `unit_id` when given (one file
// only), else the model's provenance, else the file stem. RequestError for
// no files or --unit with several.
std::vector<db::CalibrationRecord> import_records(const std::vector<std::string>& files, const std::string& unit_id);

// A unit's stored calibration with a model (version 0: the latest), the
// model checked to be finite. io::DataError naming `url` (password hidden)
// for an unknown unit or version, or a failed calibration.
db::CalibrationRecord stored_model(db::CalibrationStore& store, const std::string& url, const std::string& unit_id,
                                   int version);

// Each unit's latest model (or every successful version, as
// <unit>-v<N>.json) written as out_dir/<unit>.json, the document as stored;
// returns how many. io::DataError for a unit id that is not a file name or
// a file that is the database at `url` (its files are not overwritten).
std::size_t export_models(db::CalibrationStore& store, const std::string& url, const std::string& out_dir,
                          bool all_versions);

}  // namespace resotherm::workflow
