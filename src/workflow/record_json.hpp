#pragma once
// Private to the workflow layer: the provenance block of adev's and
// stability's JSON.
#include <nlohmann/json.hpp>

#include "resotherm/workflow/rate_record.hpp"

namespace resotherm::workflow {

// input, column, n_samples, tau0_s, tau0_from.
inline nlohmann::json provenance_json(const RateRecord& record, std::size_t n_samples) {
  return {{"input", record.path},
          {"column", record.column},
          {"n_samples", n_samples},
          {"tau0_s", record.tau0_s},
          {"tau0_from", record.tau0_source}};
}

}  // namespace resotherm::workflow
