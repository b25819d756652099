#include "resotherm/db/fleet_json.hpp"

#include <cmath>
#include <optional>

#include "resotherm/io/model_json.hpp"
#include "resotherm/model/rate_unit_label.hpp"

namespace resotherm::db {

namespace {
nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }
}  // namespace

nlohmann::ordered_json units_json(const std::vector<CalibrationRecord>& records) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const CalibrationRecord& r : records) {
    nlohmann::ordered_json u{{"unit_id", r.unit_id}, {"version", r.version}, {"status", r.status}};
    u["error"] = r.error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.error);
    std::optional<model::GyroModel> read;
    if (r.ok() && !r.model_json.empty()) try {
        read = io::model_from_json(r.model_json, r.unit_id);
      } catch (const io::DataError& e) {  // one unreadable row does not hide the lot
        u["error"] = std::string("stored model unreadable: ") + e.what();
      }
    if (read) {
      const model::GyroModel& m = *read;
      const model::AxisModel& a = m.axis();
      u["k_hz_per_c"] = number_or_null(a.thermometer.k_hz_per_c);
      u["f0_hz"] = number_or_null(a.thermometer.f0_hz);
      u["bias_coefficients"] = a.bias.coefficients;
      u["rate_unit"] = model::symbol(m.units.rate);
      u["date"] = m.provenance.date;
    } else {
      u["k_hz_per_c"] = nullptr;
      u["f0_hz"] = nullptr;
      u["bias_coefficients"] = nullptr;
      u["rate_unit"] = nullptr;
      u["date"] = nullptr;
    }
    u["stability_after"] = number_or_null(r.stability_after);
    u["stability_tau_s"] = number_or_null(r.stability_tau_s);
    u["recorded_at"] = r.recorded_at;
    u["station"] = r.station;
    u["input"] = r.input;
    u["input_sha256"] = r.input_sha256;
    u["calibration_s"] = number_or_null(r.calibration_s);
    out.push_back(u);
  }
  return out;
}

nlohmann::ordered_json stats_json(const FleetStatistics& s, const FleetOptions& options) {
  nlohmann::ordered_json q = nlohmann::ordered_json::array();
  for (const Distribution& d : s.quantities)
    q.push_back({{"quantity", d.quantity}, {"unit", d.unit}, {"count", d.count},
                 {"median", number_or_null(d.median)}, {"robust_sd", number_or_null(d.robust_sd)},
                 {"min", number_or_null(d.min)}, {"min_unit_id", d.min_unit_id},
                 {"max", number_or_null(d.max)}, {"max_unit_id", d.max_unit_id},
                 {"robust_z_skipped", d.z_skipped.empty() ? nlohmann::ordered_json(nullptr)
                                                          : nlohmann::ordered_json(d.z_skipped)}});
  nlohmann::ordered_json o = nlohmann::ordered_json::array();
  for (const Outlier& x : s.outliers)
    o.push_back({{"unit_id", x.unit_id}, {"reason", x.reason}, {"quantity", x.quantity},
                 {"value", number_or_null(x.value)}, {"robust_z", number_or_null(x.robust_z)}});
  return {{"units", s.units},         {"calibrated", s.calibrated}, {"failed", s.failed},
          {"rate_unit", model::symbol(s.rate_unit)}, {"z_threshold", options.z_threshold}, {"quantities", q},
          {"outliers", o},            {"unreadable", s.unreadable}};
}

}  // namespace resotherm::db
