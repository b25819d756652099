#pragma once
// Writing simulated logs (app layer: the sim library never does I/O).
#include <cstdint>
#include <string>
#include <vector>

#include "resotherm/sim/gyro_simulator.hpp"
#include "resotherm/sim/scenario.hpp"

namespace resotherm::workflow {

// The CSV header of a simulated log: the default columns of docs/cli-contract.md, then
// the truth columns.
std::string sim_csv_header();
// One sample as a CSV row (shortest round-trip numbers), appended to `out`.
void append_sim_row(std::string& out, const sim::SimSample& s);

// Simulates `scenario` with `seed` into `path` (io::OutputFile rules: the
// file appears only when complete). Returns the number of rows written.
std::size_t write_simulation(const sim::Scenario& scenario, std::uint64_t seed, const std::string& path);

// The same as a PX4 ULog (docs/simulator.md, "ULog output"): topic
// `sensor_gyro` as PX4 logs it (timestamp µs, device_id, x, y, z in rad/s,
// temperature °C: the die sensor's reading if the scenario has one, else
// the case sensor's; the axes x, y, z in order, a single axis as x with y
// and z zero) and topic `resotherm_sim` holding every column of the CSV
// (doubles, the CSV's names), info ver_hw "RESOTHERM_SIM". Returns rows.
std::size_t write_simulation_ulog(const sim::Scenario& scenario, std::uint64_t seed, const std::string& path);

// The device_id of the simulated sensor_gyro (fixed, so that a calibration
// of a simulated log records a known one).
inline constexpr std::uint32_t simulated_device_id = 1310988;

// The scenario a command asked for: by name, optionally under a chamber
// profile read from a CSV (columns time_s, temp_c) and with the duration or
// rate overridden (values ≤ 0 leave them). UsageError for an unknown name.
// profile_delimiter: the profile's --delimiter ("" detected).
sim::Scenario resolve_scenario(const std::string& name, const std::string& profile_path, double duration_s,
                               double rate_hz, const std::string& profile_delimiter = "");

// What `resotherm simulate` asks for: one log, or a lot of units into a folder.
struct SimulateRequest {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string out;                     // CSV ("-" = stdout), or the lot's folder
  std::string format;                  // csv | ulog; "" = ulog for an --out ending in .ulg, else csv
  std::string profile;                 // chamber profile CSV, "" = the scenario's
  std::string delimiter;               // the profile's
  double duration_s = 0.0;             // > 0 overrides
  double rate_hz = 0.0;                // > 0 overrides
  std::size_t lot = 0;                 // > 0: a lot of this many units
  std::vector<std::size_t> outliers;   // units planted out of family
  double outlier_k_factor = 1.10;
};

// Writes the log or the lot (RequestError for a request without a scenario
// or output, or lot options without --lot). Returns what was written, a line
// for stderr ("" when the log went to stdout).
std::string simulate(const SimulateRequest& request);

// Every scenario with its parameters (value, unit, source) and chamber profile.
std::string scenario_list_text();

}  // namespace resotherm::workflow
