#include "resotherm/workflow/db_request.hpp"

#include <fmt/core.h>

#include "resotherm/db/calibration_store.hpp"
#include "resotherm/db/fleet_json.hpp"
#include "resotherm/db/fleet_statistics.hpp"
#include "resotherm/io/limits_file.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/workflow/db_models.hpp"
#include "resotherm/workflow/db_text.hpp"

namespace resotherm::workflow {

namespace {

std::string dump(const nlohmann::ordered_json& j) {
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

// The commands that only read: the database must be there.
std::unique_ptr<db::CalibrationStore> existing(const std::string& url) {
  return db::open_store(url, db::OpenMode::existing);
}

}  // namespace

std::string db_units(const DbRequest& r) {
  const auto records = existing(r.url)->latest();
  return r.json ? dump(db::units_json(records)) : units_text(records);
}

std::string db_history(const DbRequest& r) {
  const auto all = existing(r.url)->history(r.unit);
  if (all.empty()) throw io::DataError(fmt::format("{}: no unit {}", db::redact_url(r.url), r.unit));
  return r.json ? dump(db::units_json(all)) : history_text(all);
}

std::string db_stats(const DbRequest& r) {
  db::FleetOptions fo;
  fo.z_threshold = r.z_threshold;
  if (!r.limits.empty()) fo.limits = io::read_limits(r.limits);
  const db::FleetStatistics s = db::fleet_statistics(existing(r.url)->latest(), fo);
  return r.json ? dump(db::stats_json(s, fo)) : stats_text(s, fo, r.limits);
}

std::string db_model(const DbRequest& r) {
  io::check_output_not_input(r.out, db::database_files(r.url));
  const auto record = stored_model(*existing(r.url), r.url, r.unit, r.version);
  io::write_text_file(r.out, record.model_json);  // the document as stored, byte for byte
  return r.out == "-" ? std::string() : fmt::format("unit {} version {} -> {}\n", r.unit, record.version, r.out);
}

void db_import(const DbRequest& r, const std::function<void(const std::string&)>& stored) {
  const auto records = import_records(r.files, r.unit);  // a bad file stores nothing
  auto store = db::open_store(r.url);
  for (std::size_t i = 0; i < records.size(); ++i)
    stored(fmt::format("{} -> unit {} version {}\n", r.files[i], records[i].unit_id, store->add(records[i])));
}

std::string db_export(const DbRequest& r) {
  auto store = existing(r.url);
  return fmt::format("{} models -> {}\n", export_models(*store, r.url, r.out, r.all_versions), r.out);
}

}  // namespace resotherm::workflow
