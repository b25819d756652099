#pragma once
// One calibration of one unit as the calibration database keeps it: the
// unit, the version the store gave it, whether it succeeded, the model
// document (MODEL.json, io/model_json.hpp) and where it came from.
// Recalibrating a unit adds a version; nothing is overwritten.
#include <cmath>
#include <string>

namespace resotherm::db {

inline constexpr const char* status_ok = "ok";
inline constexpr const char* status_failed = "failed";

struct CalibrationRecord {
  std::string unit_id;
  int version = 0;                 // 1, 2, ... per unit, assigned by the store (0: not stored yet)
  std::string status = status_ok;  // "ok" or "failed"
  std::string error;               // failed: the error, one line
  std::string recorded_at;         // ISO 8601 UTC, set by the store
  std::string station;             // who wrote it (host:pid), set by the store when empty
  std::string input;               // the log calibrated
  std::string input_sha256;        // empty when unknown
  double calibration_s = NAN;      // wall time of the calibration itself, s
  std::string model_json;          // the MODEL.json document; empty for a failed unit
  // Bias stability (GJB 2426A: SD of τ-window means) of the calibration
  // log's rate after its own model's compensation, the model's rate unit,
  // and that τ; NAN when unknown (a points table, an imported model).
  double stability_after = NAN;
  double stability_tau_s = NAN;

  bool ok() const noexcept { return status == status_ok; }
};

}  // namespace resotherm::db
