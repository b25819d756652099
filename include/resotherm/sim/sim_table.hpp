#pragma once
// A whole simulated log as named columns, for the extended scenarios: rate
// tables (reference column), die sensors, °/s output, several axes. The paper's
// and ambient scenarios keep their ten-column writer (byte-identical); this serves the
// rest and the library-level tests.
//
// Columns: time_s, chamber_temp_c, case_temp_c, then per axis a (suffix ""
// for one axis, "_x", "_y", "_z", ... for several):
//   freq{a}_hz (unless frequency_output is false; one freq_hz if shared),
//   rate{a}_<u>, and, when enabled, die_temp_c, ref_rate_<u>; then the truth:
//   resonator_temp_c, true_case_temp_c, true_freq{a}_hz, true_bias{a}_<u>,
//   true_rate{a}_<u>, true_temp_rate_c_per_min, true_die_temp_c,
//   true_scale_factor{a}_ppm. <u> is the scenario's rate unit (dph or dps).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "resotherm/sim/scenario.hpp"

namespace resotherm::sim {

struct SimTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // one per name, all the same length
  // The column called `name`; RequestError if there is none.
  std::span<const double> column(const std::string& name) const;
  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().size(); }
};

// The axis names of a scenario: {""} for one axis, {"x", "y", "z", ...} for several.
std::vector<std::string> axis_names(const Scenario& scenario);

// Runs the scenario (every axis, axis i seeded seed + i) into columns.
SimTable simulate_table(const Scenario& scenario, std::uint64_t seed);

}  // namespace resotherm::sim
