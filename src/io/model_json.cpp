#include "resotherm/io/model_json.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::io {

namespace {

double finite_number(const nlohmann::json& obj, const char* key, const std::string& where,
                     const std::string& source) {
  if (!obj.contains(key) || !obj[key].is_number())
    throw DataError(source + ": model has no number " + where + "." + key);
  double v = obj[key].get<double>();
  if (!std::isfinite(v)) throw DataError(source + ": model value " + where + "." + key + " is not finite");
  return v;
}

}  // namespace

nlohmann::json to_json(const ModelDocument& m) {
  nlohmann::json doc = m.extra.is_object() ? m.extra : nlohmann::json::object();
  doc["format"] = model_format;
  doc["version"] = model_version;
  doc["thermometer"]["k_hz_per_c"] = m.k_hz_per_c;
  doc["thermometer"]["f0_hz"] = m.f0_hz;
  doc["bias"]["coefficients"] = m.bias_coefficients;
  if (std::isfinite(m.freq_min_hz) && std::isfinite(m.freq_max_hz)) {
    doc["range"]["freq_min_hz"] = m.freq_min_hz;
    doc["range"]["freq_max_hz"] = m.freq_max_hz;
  } else {
    doc.erase("range");
  }
  return doc;
}

ModelDocument model_from_json(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != model_format)
    throw DataError(source + ": not a resotherm model (expected \"format\": \"" + model_format + "\")");
  if (!doc.contains("version") || !doc["version"].is_number_integer())
    throw DataError(source + ": model has no integer \"version\"");
  // Read at full width: get<int>() truncated 4294967297 to 1.
  const nlohmann::json& jv = doc["version"];
  const bool newer = jv.is_number_unsigned() ? jv.get<std::uint64_t>() > static_cast<std::uint64_t>(model_version)
                                             : jv.get<std::int64_t>() > model_version;
  const std::string version_text = jv.dump();
  if (newer)
    throw DataError(source + ": model version " + version_text + " is newer than this resotherm reads (" +
                    std::to_string(model_version) + "); upgrade resotherm");
  if (!jv.is_number_unsigned() && jv.get<std::int64_t>() < 1)
    throw DataError(source + ": invalid model version " + version_text);
  ModelDocument m;
  if (!doc.contains("thermometer") || !doc["thermometer"].is_object())
    throw DataError(source + ": model has no \"thermometer\" object");
  m.k_hz_per_c = finite_number(doc["thermometer"], "k_hz_per_c", "thermometer", source);
  m.f0_hz = finite_number(doc["thermometer"], "f0_hz", "thermometer", source);
  if (m.k_hz_per_c == 0.0) throw DataError(source + ": thermometer.k_hz_per_c is zero");
  if (!doc.contains("bias") || !doc["bias"].is_object() || !doc["bias"].contains("coefficients") ||
      !doc["bias"]["coefficients"].is_array())
    throw DataError(source + ": model has no array bias.coefficients");
  for (const auto& c : doc["bias"]["coefficients"]) {
    if (!c.is_number() || !std::isfinite(c.get<double>()))
      throw DataError(source + ": bias.coefficients holds a value that is not a finite number");
    m.bias_coefficients.push_back(c.get<double>());
  }
  if (doc.contains("range") && doc["range"].is_object()) {
    m.freq_min_hz = finite_number(doc["range"], "freq_min_hz", "range", source);
    m.freq_max_hz = finite_number(doc["range"], "freq_max_hz", "range", source);
  } else {
    m.freq_min_hz = -INFINITY;  // no range recorded: nothing counts as outside
    m.freq_max_hz = INFINITY;
  }
  m.extra = doc;
  check_model_finite(m, source);
  return m;
}

void check_model_finite(const ModelDocument& m, const std::string& source) {
  const auto fail = [&](const std::string& what) {
    throw DataError(source + ": model " + what + " over its calibrated range: results would not be finite");
  };
  if (!std::isfinite(m.k_hz_per_c) || m.k_hz_per_c == 0.0 || !std::isfinite(m.f0_hz)) fail("thermometer");
  for (double c : m.bias_coefficients)
    if (!std::isfinite(c)) fail("bias coefficients");
  // T̂ = (f − f0)/k is linear in f, so its ends are those of the range; q
  // is checked on a grid of T̂ (Horner, as the compensator does). Without a
  // recorded range, at f0 (T̂ = 0).
  const bool ranged = std::isfinite(m.freq_min_hz) && std::isfinite(m.freq_max_hz);
  const double t_lo = ranged ? (m.freq_min_hz - m.f0_hz) / m.k_hz_per_c : 0.0;
  const double t_hi = ranged ? (m.freq_max_hz - m.f0_hz) / m.k_hz_per_c : 0.0;
  if (!std::isfinite(t_lo) || !std::isfinite(t_hi)) fail("thermometer T = (f - f0)/k");
  constexpr int steps = 64;
  for (int i = 0; i <= steps; ++i) {
    const double t = t_lo + (t_hi - t_lo) * (static_cast<double>(i) / steps);
    double q = 0.0;
    for (auto c = m.bias_coefficients.rbegin(); c != m.bias_coefficients.rend(); ++c) q = q * t + *c;
    // Finite with room to spare: rate − q must stay finite for any finite
    // rate a gyro reports.
    if (!std::isfinite(t) || !(std::abs(q) < 1e300)) fail("bias q(T)");
  }
}

ModelDocument read_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open model file");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::out_of_range&) {
    // e.g. a number too large for a double: found by fuzzing.
    throw DataError(path + ": not a valid model file (a number is out of range)");
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the offset of the fault; turn it into line:column.
    const std::string text = ss.str();
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    throw DataError(path + ":" + std::to_string(line) + ":" + std::to_string(col) +
                    ": not valid JSON (truncated or corrupt model file)");
  }
  return model_from_json(doc, path);
}

void write_model(const std::string& path, const ModelDocument& model) {
  check_model_finite(model, path == "-" ? "<stdout>" : path);
  write_text_file(path, json_text(to_json(model)) + "\n");
}

}  // namespace resotherm::io
