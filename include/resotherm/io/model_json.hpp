#pragma once
// MODEL.json, the calibration result (design §5):
// {"format": "resotherm-model", "version": 1,
//  "thermometer": {"k_hz_per_c": k, "f0_hz": f0},
//  "bias": {"coefficients": [c0, c1, ...]}, "range": {...}, ...}
// q = Σ cᵢ·T̂ⁱ with T̂ = (f − f0)/k. A foreign format or a newer version is
// refused with a DataError.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "resotherm/core/compensator.hpp"

namespace resotherm::io {

inline constexpr const char* model_format = "resotherm-model";
inline constexpr int model_version = 1;

struct ModelDocument {
  double k_hz_per_c = 0.0;
  double f0_hz = 0.0;
  std::vector<double> bias_coefficients;  // ascending plain powers of T̂, rate unit
  double freq_min_hz = 0.0;               // calibrated frequency range, Hz
  double freq_max_hz = 0.0;
  // Everything else the calibration reports (quality figures, plateaus,
  // units); kept verbatim on read and merged on write.
  nlohmann::json extra = nlohmann::json::object();
};

nlohmann::json to_json(const ModelDocument& model);
// Validates format, version and values; `source` names the file in errors.
ModelDocument model_from_json(const nlohmann::json& doc, const std::string& source);

// A DataError unless the thermometer and the bias give finite results over
// the calibrated frequency range (k = 1e-300 makes T̂ infinite, say).
void check_model_finite(const ModelDocument& model, const std::string& source);

ModelDocument read_model(const std::string& path);
void write_model(const std::string& path, const ModelDocument& model);

// The model as the embeddable core holds it; DataError if it has more
// coefficients than the capacity.
template <typename Scalar, std::size_t Capacity = 8>
core::CompensationModel<Scalar, Capacity> to_core(const ModelDocument& m);

}  // namespace resotherm::io

#include "resotherm/io/model_json_inl.hpp"
