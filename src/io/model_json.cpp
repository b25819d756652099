#include "resotherm/io/model_json.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "resotherm/core/polynomial.hpp"
#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_object_keys.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::io {

using nlohmann::json;
using namespace resotherm::model;

namespace {

// ---- writing ---------------------------------------------------------------

// Quality figures a model does not carry are left out rather than written as null.
void put(json& j, const char* key, double v) {
  if (std::isfinite(v)) j[key] = v;
}

json thermometer_json(const ThermometerModel& t) {
  json j = {{"kind", core::thermometer_kind_name(t.kind)}};
  switch (t.kind) {
    case ThermometerKind::frequency:
      j["model"] = "f = k_hz_per_c * T + f0_hz (seed paper eq. 13)";
      j["k_hz_per_c"] = t.k_hz_per_c;
      j["f0_hz"] = t.f0_hz;
      put(j, "k_std_error_hz_per_c", t.k_std_error_hz_per_c);
      put(j, "f0_std_error_hz", t.f0_std_error_hz);
      put(j, "max_residual_hz", t.max_residual_hz);
      if (std::isfinite(t.nonlinearity)) {
        j["nonlinearity"] = t.nonlinearity;
        j["nonlinearity_definition"] = "max |residual| / (f_max - f_min) of the points";
      }
      put(j, "residual_sd_hz", t.residual_sd_hz);
      put(j, "r_squared", t.r_squared);
      if (!t.lag_time_constants_s.empty()) j["lag_time_constants_s"] = t.lag_time_constants_s;
      break;
    case ThermometerKind::sensor:
      j["model"] = "x = the sensor's temperature, °C";
      break;
    case ThermometerKind::none:
      j["model"] = "x = f - freq_ref_hz, Hz (no temperature reference)";
      j["freq_ref_hz"] = t.freq_ref_hz;
      break;
  }
  return j;
}

json bias_json(const BiasModel& b, ThermometerKind kind) {
  json j;
  j["model"] = kind == ThermometerKind::frequency
                   ? "q = sum c_i * That^i, That = (f - f0_hz) / k_hz_per_c in °C (seed paper eqs. 12, 16)"
                   : kind == ThermometerKind::sensor ? "q = sum c_i * T^i, T the sensor's temperature in °C"
                                                     : "q = sum c_i * (f - freq_ref_hz)^i, f in Hz";
  j["coefficients"] = b.coefficients;
  if (!b.std_errors.empty()) j["std_errors"] = b.std_errors;
  if (!b.covariance.empty()) j["covariance"] = b.covariance;
  if (b.order >= 0) {
    j["order"] = b.order;
    j["order_forced"] = b.order_forced;
    j["order_criterion"] = b.order_criterion;
    json scores = json::array();
    for (const auto& s : b.order_scores)
      scores.push_back({{"order", s.order}, {"score", s.score}, {"residual_sd", s.residual_sd}});
    j["order_scores"] = scores;
  }
  put(j, "max_residual", b.max_residual);
  put(j, "residual_sd", b.residual_sd);
  put(j, "r_squared", b.r_squared);
  if (b.rate_term)
    j["rate_term"] = {{"coefficient", b.rate_term->coefficient},
                      {"filter_tau_s", b.rate_term->filter_tau_s},
                      {"model", "d * dx/dt, dx/dt per minute by the causal estimator of core/temperature_rate.hpp"}};
  return j;
}

json range_json(const ModelRange& r) {
  json j = json::object();
  if (r.recorded()) {
    j["freq_min_hz"] = r.freq_min_hz;
    j["freq_max_hz"] = r.freq_max_hz;
  }
  put(j, "temp_hat_min_c", r.temp_hat_min_c);
  put(j, "temp_hat_max_c", r.temp_hat_max_c);
  if (!r.widening.empty()) j["widening"] = r.widening;
  return j;
}

json point_json(const FittedPoint& p) {
  json j = {{"temp_c", p.temp_c}, {"freq_hz", p.freq_hz}, {"rate", p.rate}};
  put(j, "temp_hat_c", p.temp_hat_c);
  put(j, "thermometer_residual_hz", p.thermometer_residual_hz);
  put(j, "bias_residual", p.bias_residual);
  return j;
}

json axis_json(const AxisModel& a) {
  json j;
  j["name"] = a.name;
  j["rate_col"] = a.rate_col;
  j["freq_col"] = a.freq_col;
  j["sensor_col"] = a.sensor_col;
  j["thermometer"] = thermometer_json(a.thermometer);
  j["bias"] = bias_json(a.bias, a.thermometer.kind);
  if (a.scale_factor) {
    j["scale_factor"] = {{"model", "SF = 1 + 1e-6 * sum s_i * x^i; output = SF * rate + q"},
                         {"coefficients_ppm", a.scale_factor->coefficients_ppm}};
    if (!a.scale_factor->std_errors_ppm.empty()) j["scale_factor"]["std_errors_ppm"] = a.scale_factor->std_errors_ppm;
  }
  const json range = range_json(a.range);
  if (!range.empty()) j["range"] = range;
  json points = json::array();
  for (const auto& p : a.points) points.push_back(point_json(p));
  j["points"] = points;
  return j;
}

json plateau_json(const PlateauRecord& p) {
  json j = {{"used", p.used},
            {"settled", p.settled},
            {"hold_start_s", p.hold_start_s},
            {"hold_end_s", p.hold_end_s},
            {"chamber_temp_c", p.chamber_temp_c},
            {"chamber_temp_sd_c", p.chamber_temp_sd_c},
            {"freq_hz", p.freq_hz},
            {"freq_sd_hz", p.freq_sd_hz},
            {"rate", p.rate},
            {"rate_sd", p.rate_sd},
            {"samples", p.samples}};
  put(j, "tail_start_s", p.tail_start_s);
  put(j, "tail_end_s", p.tail_end_s);
  put(j, "temp_rate_c_per_min", p.temp_rate_c_per_min);
  if (!p.note.empty()) j["note"] = p.note;
  return j;
}

json pairs_json(const std::vector<std::pair<std::string, std::string>>& pairs) {
  json j = json::object();
  for (const auto& [k, v] : pairs) j[k] = v;
  return j;
}

json provenance_json(const Provenance& p) {
  json j = json::object();
  auto text = [&j](const char* key, const std::string& v) {
    if (!v.empty()) j[key] = v;
  };
  text("unit_id", p.unit_id);
  text("date", p.date);
  text("resotherm_version", p.resotherm_version);
  text("input", p.input);
  text("input_sha256", p.input_sha256);
  if (p.rows) j["rows"] = p.rows;
  text("mode", p.mode);
  text("made_by", p.made_by);
  if (p.device_id) j["device_id"] = *p.device_id;
  if (!p.columns.empty()) j["columns"] = pairs_json(p.columns);
  if (!p.options.empty()) j["options"] = pairs_json(p.options);
  return j;
}

// ---- reading ---------------------------------------------------------------

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& what) const { throw DataError(fmt::format("{}: {}", source, what)); }

  const json& object(const json& parent, const char* key, const std::string& where) const {
    if (!parent.contains(key) || !parent[key].is_object())
      fail(fmt::format("model has no \"{}{}\" object", where, key));
    return parent[key];
  }
  double number(const json& obj, const char* key, const std::string& where) const {
    if (!obj.contains(key) || !obj[key].is_number()) fail(fmt::format("model has no number {}{}", where, key));
    return finite(obj[key], where + key);
  }
  double finite(const json& v, const std::string& where) const {
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(fmt::format("model value {} is not finite", where));
    return d;
  }
  // An optional figure: absent or null is not_given.
  double optional(const json& obj, const char* key, const std::string& where) const {
    if (!obj.contains(key) || obj[key].is_null()) return not_given;
    if (!obj[key].is_number()) fail(fmt::format("model value {}{} is not a number", where, key));
    return finite(obj[key], where + key);
  }
  bool flag(const json& obj, const char* key) const {
    return obj.contains(key) && obj[key].is_boolean() && obj[key].get<bool>();
  }
  std::string text(const json& obj, const char* key) const {
    return obj.contains(key) && obj[key].is_string() ? obj[key].get<std::string>() : std::string();
  }
  std::vector<double> numbers(const json& obj, const char* key, const std::string& where, bool required) const {
    std::vector<double> out;
    if (!obj.contains(key)) {
      if (required) fail(fmt::format("model has no array {}{}", where, key));
      return out;
    }
    if (!obj[key].is_array()) fail(fmt::format("model has no array {}{}", where, key));
    for (const auto& c : obj[key]) {
      if (!c.is_number() || !std::isfinite(c.get<double>()))
        fail(fmt::format("{}{} holds a value that is not a finite number", where, key));
      out.push_back(c.get<double>());
    }
    return out;
  }
};

ThermometerModel read_thermometer(const Reader& r, const json& t, const std::string& where) {
  ThermometerModel m;
  const std::string kind = t.contains("kind") ? r.text(t, "kind") : "frequency";
  const std::optional<ThermometerKind> parsed = core::parse_thermometer_kind(kind);
  if (!parsed) r.fail(fmt::format("{}kind must be frequency, sensor or none", where));
  m.kind = *parsed;
  if (m.kind == ThermometerKind::frequency) {
    m.k_hz_per_c = r.number(t, "k_hz_per_c", where);
    m.f0_hz = r.number(t, "f0_hz", where);
    if (m.k_hz_per_c == 0.0) r.fail(fmt::format("{}k_hz_per_c is zero", where));
    m.k_std_error_hz_per_c = r.optional(t, "k_std_error_hz_per_c", where);
    m.f0_std_error_hz = r.optional(t, "f0_std_error_hz", where);
    m.max_residual_hz = r.optional(t, "max_residual_hz", where);
    m.nonlinearity = r.optional(t, "nonlinearity", where);
    m.residual_sd_hz = r.optional(t, "residual_sd_hz", where);
    m.r_squared = r.optional(t, "r_squared", where);
    m.lag_time_constants_s = r.numbers(t, "lag_time_constants_s", where, false);
  } else if (m.kind == ThermometerKind::none) {
    m.freq_ref_hz = r.number(t, "freq_ref_hz", where);
  }
  return m;
}

BiasModel read_bias(const Reader& r, const json& b, const std::string& where) {
  BiasModel m;
  m.coefficients = r.numbers(b, "coefficients", where, true);
  if (m.coefficients.empty()) r.fail(fmt::format("{}coefficients is empty (the polynomial needs c0 at least)", where));
  m.std_errors = r.numbers(b, "std_errors", where, false);
  if (b.contains("covariance") && b["covariance"].is_array())
    for (const auto& row : b["covariance"]) {
      if (!row.is_array()) r.fail(fmt::format("{}covariance is not a matrix", where));
      std::vector<double> v;
      for (const auto& c : row) {
        if (!c.is_number()) r.fail(fmt::format("{}covariance holds a value that is not a number", where));
        v.push_back(r.finite(c, where + "covariance"));
      }
      m.covariance.push_back(std::move(v));
    }
  if (b.contains("order") && b["order"].is_number_integer()) {
    m.order = b["order"].get<int>();
    if (m.order < 0 || static_cast<std::size_t>(m.order) + 1 != m.coefficients.size())
      r.fail(fmt::format("{}order {} does not match its {} coefficients", where, m.order, m.coefficients.size()));
    m.order_forced = r.flag(b, "order_forced");
    m.order_criterion = r.text(b, "order_criterion");
    if (b.contains("order_scores") && b["order_scores"].is_array())
      for (const auto& s : b["order_scores"])
        if (s.is_object() && s.contains("order") && s["order"].is_number_integer())
          m.order_scores.push_back({s["order"].get<int>(), r.optional(s, "score", where + "order_scores."),
                                    r.optional(s, "residual_sd", where + "order_scores.")});
  }
  m.max_residual = r.optional(b, "max_residual", where);
  m.residual_sd = r.optional(b, "residual_sd", where);
  m.r_squared = r.optional(b, "r_squared", where);
  if (b.contains("rate_term")) {
    const json& t = r.object(b, "rate_term", where);
    m.rate_term = RateTerm{r.number(t, "coefficient", where + "rate_term."),
                           r.number(t, "filter_tau_s", where + "rate_term.")};
    if (!(m.rate_term->filter_tau_s > 0)) r.fail(fmt::format("{}rate_term.filter_tau_s must be > 0", where));
  }
  return m;
}

ModelRange read_range(const Reader& r, const json& parent, const std::string& where) {
  ModelRange m;
  if (!parent.contains("range")) return m;  // no limits: nothing counts as outside
  const json& g = r.object(parent, "range", where);
  if (g.contains("freq_min_hz") || g.contains("freq_max_hz")) {
    m.freq_min_hz = r.number(g, "freq_min_hz", where + "range.");
    m.freq_max_hz = r.number(g, "freq_max_hz", where + "range.");
  }
  m.temp_hat_min_c = r.optional(g, "temp_hat_min_c", where + "range.");
  m.temp_hat_max_c = r.optional(g, "temp_hat_max_c", where + "range.");
  if (m.freq_min_hz > m.freq_max_hz) r.fail(fmt::format("{}range.freq_min_hz is above range.freq_max_hz", where));
  if (m.temp_hat_min_c > m.temp_hat_max_c)
    r.fail(fmt::format("{}range.temp_hat_min_c is above range.temp_hat_max_c", where));
  m.widening = r.text(g, "widening");
  return m;
}

std::vector<FittedPoint> read_points(const Reader& r, const json& parent) {
  std::vector<FittedPoint> out;
  if (!parent.contains("points") || !parent["points"].is_array()) return out;
  for (const auto& p : parent["points"]) {
    if (!p.is_object()) r.fail("points holds a value that is not an object");
    out.push_back({r.number(p, "temp_c", "points."), r.number(p, "freq_hz", "points."), r.number(p, "rate", "points."),
                   r.optional(p, "temp_hat_c", "points."), r.optional(p, "thermometer_residual_hz", "points."),
                   r.optional(p, "bias_residual", "points.")});
  }
  return out;
}

AxisModel read_axis(const Reader& r, const json& a, const std::string& where) {
  AxisModel m;
  m.name = r.text(a, "name");
  m.rate_col = r.text(a, "rate_col");
  m.freq_col = r.text(a, "freq_col");
  m.sensor_col = r.text(a, "sensor_col");
  m.thermometer = read_thermometer(r, r.object(a, "thermometer", where), where + "thermometer.");
  m.bias = read_bias(r, r.object(a, "bias", where), where + "bias.");
  if (a.contains("scale_factor")) {
    const json& s = r.object(a, "scale_factor", where);
    m.scale_factor = ScaleFactorModel{r.numbers(s, "coefficients_ppm", where + "scale_factor.", true),
                                      r.numbers(s, "std_errors_ppm", where + "scale_factor.", false)};
  }
  m.range = read_range(r, a, where);
  m.points = read_points(r, a);
  return m;
}

std::vector<std::pair<std::string, std::string>> read_pairs(const json& obj, const char* key) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!obj.contains(key) || !obj[key].is_object()) return out;
  for (const auto& [k, v] : obj[key].items()) out.emplace_back(k, v.is_string() ? v.get<std::string>() : v.dump());
  return out;
}

Provenance read_provenance(const Reader& r, const json& p) {
  Provenance m;
  m.unit_id = r.text(p, "unit_id");
  m.date = r.text(p, "date");
  m.resotherm_version = r.text(p, "resotherm_version");
  m.input = r.text(p, "input");
  m.input_sha256 = r.text(p, "input_sha256");
  if (p.contains("rows") && p["rows"].is_number_unsigned()) m.rows = p["rows"].get<std::size_t>();
  m.mode = r.text(p, "mode");
  m.made_by = r.text(p, "made_by");
  if (p.contains("device_id")) {
    if (!p["device_id"].is_number_integer()) r.fail("model value provenance.device_id is not an integer");
    m.device_id = p["device_id"].get<std::int64_t>();
  }
  m.columns = read_pairs(p, "columns");
  m.options = read_pairs(p, "options");
  return m;
}

std::optional<PlateauSummary> read_plateaus(const Reader& r, const json& doc) {
  if (!doc.contains("plateaus") || !doc["plateaus"].is_object()) return std::nullopt;
  const json& p = doc["plateaus"];
  PlateauSummary s;
  if (p.contains("criterion") && p["criterion"].is_object()) {
    const json& c = p["criterion"];
    const std::string w = "plateaus.criterion.";
    s.window_s = r.optional(c, "window_s", w);
    s.max_chamber_rate_c_per_min = r.optional(c, "max_chamber_rate_c_per_min", w);
    s.max_temp_rate_c_per_min = r.optional(c, "max_temp_rate_c_per_min", w);
    s.min_settled_s = r.optional(c, "min_settled_s", w);
    s.tail_fraction = r.optional(c, "tail_fraction", w);
  }
  s.k_rough_hz_per_c = r.optional(p, "k_rough_hz_per_c", "plateaus.");
  s.warning = r.text(p, "warning");
  if (p.contains("holds") && p["holds"].is_array())
    for (const auto& h : p["holds"]) {
      if (!h.is_object()) r.fail("plateaus.holds holds a value that is not an object");
      const std::string w = "plateaus.holds.";
      PlateauRecord x;
      x.used = r.flag(h, "used");
      x.settled = r.flag(h, "settled");
      x.hold_start_s = r.optional(h, "hold_start_s", w);
      x.hold_end_s = r.optional(h, "hold_end_s", w);
      x.chamber_temp_c = r.optional(h, "chamber_temp_c", w);
      x.chamber_temp_sd_c = r.optional(h, "chamber_temp_sd_c", w);
      x.freq_hz = r.optional(h, "freq_hz", w);
      x.freq_sd_hz = r.optional(h, "freq_sd_hz", w);
      x.rate = r.optional(h, "rate", w);
      x.rate_sd = r.optional(h, "rate_sd", w);
      if (h.contains("samples") && h["samples"].is_number_unsigned()) x.samples = h["samples"].get<std::size_t>();
      x.tail_start_s = r.optional(h, "tail_start_s", w);
      x.tail_end_s = r.optional(h, "tail_end_s", w);
      x.temp_rate_c_per_min = r.optional(h, "temp_rate_c_per_min", w);
      x.note = r.text(h, "note");
      s.holds.push_back(x);
    }
  return s;
}

json parse(std::string_view text, const std::string& source) {
  try {
    return parse_json_unique_keys(text);
  } catch (const DuplicateJsonKey& d) {
    throw DataError(
        fmt::format("{}: key \"{}\" appears twice in one object (an edit left both?)", source, printable(d.key, 64)));
  } catch (const json::out_of_range&) {
    // e.g. a number too large for a double: found by fuzzing.
    throw DataError(fmt::format("{}: not a valid model file (a number is out of range)", source));
  } catch (const json::parse_error& e) {
    // e.byte is the offset of the fault; turn it into line:column.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw DataError(fmt::format("{}:{}:{}: not valid JSON (truncated or corrupt model file)", source, line, col));
  }
}

}  // namespace

std::string model_to_json(const GyroModel& m) {
  json doc;
  doc["format"] = model_format;
  doc["version"] = model_version;
  json axes = json::array();
  for (const auto& a : m.axes) axes.push_back(axis_json(a));
  doc["axes"] = axes;
  // Axis 0 at top level, where version 1 readers look (docs/model-format.md).
  if (!m.axes.empty()) {
    for (const char* key : {"thermometer", "bias", "range"})
      if (axes[0].contains(key)) doc[key] = axes[0][key];
  }
  doc["units"] = {{"time", m.units.time},
                  {"frequency", m.units.frequency},
                  {"temperature", m.units.temperature},
                  {"rate", model::symbol(m.units.rate)}};
  if (!m.method.empty()) doc["method"] = m.method;
  doc["provenance"] = provenance_json(m.provenance);
  if (m.plateaus) {
    const PlateauSummary& p = *m.plateaus;
    json holds = json::array();
    for (const auto& h : p.holds) holds.push_back(plateau_json(h));
    doc["plateaus"] = {{"criterion",
                        {{"window_s", p.window_s},
                         {"max_chamber_rate_c_per_min", p.max_chamber_rate_c_per_min},
                         {"max_temp_rate_c_per_min", p.max_temp_rate_c_per_min},
                         {"min_settled_s", p.min_settled_s},
                         {"tail_fraction", p.tail_fraction}}},
                       {"k_rough_hz_per_c", p.k_rough_hz_per_c},
                       {"warning", p.warning},
                       {"holds", holds}};
  }
  // Names that are not UTF-8 are written with U+FFFD rather than aborting.
  return json_text(doc) + "\n";
}

GyroModel model_from_json(std::string_view text, const std::string& source) {
  const json doc = parse(text, source);
  const Reader r{source};
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != model_format)
    r.fail(fmt::format("not a resotherm model (expected \"format\": \"{}\")", model_format));
  if (!doc.contains("version") || !doc["version"].is_number_integer()) r.fail("model has no integer \"version\"");
  // Compared as a 64-bit integer: a huge version must not wrap into a readable one.
  const json& v = doc["version"];
  const std::int64_t version =
      v.is_number_unsigned() ? static_cast<std::int64_t>(std::min<std::uint64_t>(v.get<std::uint64_t>(), INT64_MAX))
                             : v.get<std::int64_t>();
  if (version > model_version)
    r.fail(fmt::format("model version {} is newer than this resotherm reads ({}); upgrade resotherm", v.dump(),
                       model_version));
  if (version < 1) r.fail(fmt::format("invalid model version {}", v.dump()));
  GyroModel m;
  if (version >= 2 && doc.contains("axes")) {
    if (!doc["axes"].is_array() || doc["axes"].empty()) r.fail("model has no axes");
    for (std::size_t i = 0; i < doc["axes"].size(); ++i) {
      if (!doc["axes"][i].is_object()) r.fail("axes holds a value that is not an object");
      m.axes.push_back(read_axis(r, doc["axes"][i], ""));
      for (std::size_t j = 0; j < i; ++j)
        if (!m.axes[i].rate_col.empty() && m.axes[j].rate_col == m.axes[i].rate_col)
          r.fail(fmt::format("axes {} and {} both compensate column '{}'", j, i, m.axes[i].rate_col));
    }
    // The top-level copies of axis 0 (for version 1 readers) are not read:
    // one edited alone would be ignored without a word.
    for (const char* key : {"thermometer", "bias", "range"})
      if (doc.contains(key) && doc["axes"][0].value(key, json()) != doc[key])
        r.fail(
            fmt::format("the top-level \"{}\" differs from axes[0]'s, which is the one used: edit both "
                        "alike (the top-level copy is for version 1 readers)",
                        key));
  } else {
    // Version 1: one axis at top level, the frequency as thermometer.
    m.axes.push_back(read_axis(r, doc, ""));
    if (doc.contains("source") && doc["source"].is_object()) {
      const json& s = doc["source"];
      m.provenance = read_provenance(r, s);
      auto& axis = m.axes[0];
      for (const auto& [role, col] : m.provenance.columns) {
        if (role == "rate") axis.rate_col = axis.name = col;
        if (role == "freq") axis.freq_col = col;
      }
    }
  }
  if (doc.contains("units") && doc["units"].is_object()) {
    const json& u = doc["units"];
    for (auto [key, field] : {std::pair{"time", &m.units.time}, std::pair{"frequency", &m.units.frequency},
                              std::pair{"temperature", &m.units.temperature}})
      if (u.contains(key) && u[key].is_string()) *field = u[key].get<std::string>();
    // Any spelling of a known unit is that unit; other text is kept as its label.
    if (u.contains("rate") && u["rate"].is_string()) m.units.rate = model::rate_unit_label(u["rate"].get<std::string>());
  }
  m.method = r.text(doc, "method");
  if (doc.contains("provenance") && doc["provenance"].is_object()) m.provenance = read_provenance(r, doc["provenance"]);
  m.plateaus = read_plateaus(r, doc);
  check_model_finite(m, source);
  return m;
}

void check_model_finite(const GyroModel& m, const std::string& source) {
  for (const AxisModel& a : m.axes) {
    const auto fail = [&](const std::string& what) {
      throw DataError(fmt::format("{}: model {}{} over its calibrated range: results would not be finite", source,
                                  (a.name.empty() ? std::string() : fmt::format("axis '{}' ", a.name)), what));
    };
    const ThermometerModel& t = a.thermometer;
    // The thermometer variable x at the ends of the range (linear in f or
    // T_sensor); without a recorded range, x = 0.
    double x_lo = 0.0, x_hi = 0.0;
    switch (t.kind) {
      case ThermometerKind::frequency:
        if (!std::isfinite(t.k_hz_per_c) || t.k_hz_per_c == 0.0 || !std::isfinite(t.f0_hz)) fail("thermometer");
        if (a.range.recorded()) {
          x_lo = (a.range.freq_min_hz - t.f0_hz) / t.k_hz_per_c;
          x_hi = (a.range.freq_max_hz - t.f0_hz) / t.k_hz_per_c;
        }
        break;
      case ThermometerKind::sensor:
        if (std::isfinite(a.range.temp_hat_min_c) && std::isfinite(a.range.temp_hat_max_c)) {
          x_lo = a.range.temp_hat_min_c;
          x_hi = a.range.temp_hat_max_c;
        }
        break;
      case ThermometerKind::none:
        if (a.range.recorded()) {
          x_lo = a.range.freq_min_hz - t.freq_ref_hz;
          x_hi = a.range.freq_max_hz - t.freq_ref_hz;
        }
        break;
    }
    if (!std::isfinite(x_lo) || !std::isfinite(x_hi)) fail("thermometer");
    const auto& c = a.bias.coefficients;
    const std::vector<double> no_sf;
    const auto& s = a.scale_factor ? a.scale_factor->coefficients_ppm : no_sf;
    constexpr int steps = 64;
    for (int i = 0; i <= steps; ++i) {
      const double x = x_lo + (x_hi - x_lo) * (static_cast<double>(i) / steps);
      // Finite with room to spare: rate − q must stay finite for any finite rate a gyro reports.
      if (!(std::abs(core::evaluate_polynomial(c.data(), c.size(), x)) < 1e300)) fail("bias q(x)");
      const double sf = 1.0 + 1e-6 * core::evaluate_polynomial(s.data(), s.size(), x);
      if (!std::isfinite(sf) || sf == 0.0) fail("scale factor");
    }
  }
}

GyroModel read_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(fmt::format("{}: cannot open model file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return model_from_json(ss.str(), path);
}

void write_model(const std::string& path, const GyroModel& model) {
  check_model_finite(model, path == "-" ? "<stdout>" : path);
  write_text_file(path, model_to_json(model));
}

}  // namespace resotherm::io
