#pragma once
// Records for the store tests: a small model document per unit.
#include <string>

#include "resotherm/db/calibration_record.hpp"
#include "resotherm/io/model_json.hpp"

namespace resotherm::test {

inline std::string tiny_model_json(const std::string& unit, double k) {
  model::GyroModel m;
  m.axes.resize(1);
  m.axis().thermometer.k_hz_per_c = k;
  m.axis().thermometer.f0_hz = 3837.5;
  m.axis().bias.coefficients = {1469.5, -36.9, -0.25};
  m.units.rate = {resotherm::core::RateUnit::deg_per_h, {}};
  m.provenance.unit_id = unit;
  return io::model_to_json(m);
}

inline db::CalibrationRecord ok_record(const std::string& unit, double k) {
  db::CalibrationRecord r;
  r.unit_id = unit;
  r.input = unit + ".csv";
  r.model_json = tiny_model_json(unit, k);
  r.calibration_s = 0.25;
  return r;
}

}  // namespace resotherm::test
