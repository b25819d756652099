#include "resotherm/io/limits_file.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_object_keys.hpp"

namespace resotherm::io {

namespace {

using json = nlohmann::json;

// 1-based line and column of byte `offset` of `text`.
std::pair<int, int> line_column(const std::string& text, std::size_t offset) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') line++, col = 1;
    else col += (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
  }
  return {line, col};
}

// Where "key" first appears as a key after `from` (nlohmann keeps no positions).
std::size_t key_offset(const std::string& text, const std::string& key, std::size_t from = 0) {
  const std::size_t at = text.find("\"" + key + "\"", from);
  return at == std::string::npos ? 0 : at;
}

std::string where(const std::string& source, const std::string& text, std::size_t offset) {
  const auto [line, col] = line_column(text, offset);
  return fmt::format("{}:{}:{}", source, line, col);
}

std::string number_text(double v) { return fmt::format("{:.4g}", v); }

}  // namespace

std::vector<Limit> parse_limits(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = parse_json_unique_keys(text);
  } catch (const DuplicateJsonKey& d) {
    const std::string quoted = "\"" + d.key + "\"";  // its second place in the text (near enough to point at)
    const std::size_t second = text.find(quoted, text.find(quoted) + 1);
    throw DataError(fmt::format("{}: key {} appears twice in one object",
                                where(source, text, second == std::string::npos ? 0 : second), printable(quoted, 66)));
  } catch (const json::parse_error& e) {
    throw DataError(fmt::format("{}: not valid JSON", where(source, text, e.byte ? e.byte - 1 : 0)));
  } catch (const json::exception&) {
    throw DataError(fmt::format("{}:1:1: not valid JSON (a number is out of range)", source));
  }
  if (!doc.is_object())
    throw DataError(
        fmt::format("{}:1:1: limits must be an object of {{\"quantity\": {{\"min\": …, \"max\": …}}}}", source));
  std::vector<Limit> out;
  // nlohmann's object is sorted by key: put the entries back in file order.
  std::vector<std::pair<std::size_t, std::string>> keys;
  for (auto it = doc.begin(); it != doc.end(); ++it) keys.emplace_back(key_offset(text, it.key()), it.key());
  std::sort(keys.begin(), keys.end());
  for (const auto& [offset, name] : keys) {
    const json& entry = doc[name];
    const std::string at = where(source, text, offset);
    if (!entry.is_object()) throw DataError(fmt::format("{}: limit '{}' must be {{\"min\": …, \"max\": …}}", at, name));
    Limit l;
    l.quantity = name;
    std::tie(l.line, l.column) = line_column(text, offset);
    for (auto it = entry.begin(); it != entry.end(); ++it) {
      const std::string bound_at = where(source, text, key_offset(text, it.key(), offset));
      if (it.key() != "min" && it.key() != "max")
        throw DataError(fmt::format("{}: limit '{}': unknown key '{}' (min or max)", bound_at, name, it.key()));
      if (!it->is_number() || !std::isfinite(it->get<double>()))
        throw DataError(fmt::format("{}: limit '{}': {} must be a finite number", bound_at, name, it.key()));
      (it.key() == "min" ? l.min : l.max) = it->get<double>();
    }
    if (!l.min && !l.max) throw DataError(fmt::format("{}: limit '{}' has neither min nor max", at, name));
    if (l.min && l.max && *l.min > *l.max)
      throw DataError(
          fmt::format("{}: limit '{}': min {} is above max {}", at, name, number_text(*l.min), number_text(*l.max)));
    out.push_back(l);
  }
  return out;
}

std::vector<Limit> read_limits(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(fmt::format("{}: cannot read the limits file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_limits(ss.str(), path);
}

}  // namespace resotherm::io
