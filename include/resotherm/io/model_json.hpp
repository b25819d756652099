#pragma once
// MODEL.json, the calibration result (docs/model-format.md), format version 2: the
// serialisation of model::GyroModel.
// {"format": "resotherm-model", "version": 2,
//  "thermometer": {...}, "bias": {"coefficients": [c0, c1, ...], ...}, "range": {...},   <- axis 0, as version 1
//  "axes": [{"name", "rate_col", "thermometer", "bias", "scale_factor", "range", "points"}, ...],
//  "units", "method", "provenance", "plateaus"}
// Version 1 files (one axis, the frequency as thermometer) still read. A
// foreign format, a newer version or a value that is not finite is refused
// with a DataError naming the file.
#include <string>
#include <string_view>

#include "resotherm/core/compensator.hpp"
#include "resotherm/model/gyro_model.hpp"

namespace resotherm::io {

inline constexpr const char* model_format = "resotherm-model";
inline constexpr int model_version = 2;

// The MODEL.json text (two-space indented, newline-terminated).
std::string model_to_json(const model::GyroModel& model);
// Parses and validates; `source` names the file in errors.
model::GyroModel model_from_json(std::string_view text, const std::string& source);

model::GyroModel read_model(const std::string& path);
void write_model(const std::string& path, const model::GyroModel& model);

// A DataError unless every axis gives finite results over its calibrated
// range (k = 1e-300 makes T̂ infinite, say); read_model and write_model check.
void check_model_finite(const model::GyroModel& model, const std::string& source);

// One axis as the embeddable core holds it; DataError if it has more
// coefficients than the capacity or terms the core does not evaluate.
template <typename Scalar, std::size_t Capacity = 8>
core::CompensationModel<Scalar, Capacity> to_core(const model::AxisModel& axis);

}  // namespace resotherm::io

#include "resotherm/io/model_json_inl.hpp"
