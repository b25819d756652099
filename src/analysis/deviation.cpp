#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

std::string statistic_names(std::string_view separator) {
  std::string out;
  for (const auto& s : all_statistics) {
    if (!out.empty()) out += separator;
    out += s.name;
  }
  return out;
}

}  // namespace resotherm::analysis
