#pragma once
// JSON as text that never throws: file and column names that are not UTF-8
// would make nlohmann's dump() throw after all the work of a run; their bad
// bytes become U+FFFD instead (the rest of the name is carried through).
#include <nlohmann/json.hpp>
#include <string>

namespace resotherm::io {

std::string json_text(const nlohmann::json& doc, int indent = 2);

}  // namespace resotherm::io
