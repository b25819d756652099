#include "resotherm/io/json_text.hpp"

namespace resotherm::io {

std::string json_text(const nlohmann::json& doc, int indent) {
  return doc.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace resotherm::io
