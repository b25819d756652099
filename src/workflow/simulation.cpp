#include "resotherm/workflow/simulation.hpp"

#include <fmt/core.h>

#include <cmath>

#include "resotherm/workflow/request_error.hpp"
#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/io/ulog_writer.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/sim/sim_table.hpp"
#include "resotherm/workflow/lot_simulation.hpp"

namespace resotherm::workflow {

std::string sim_csv_header() {
  return "time_s,chamber_temp_c,case_temp_c,freq_hz,rate_dph,"
         "resonator_temp_c,true_case_temp_c,true_freq_hz,true_bias_dph,true_rate_dph\n";
}

void append_sim_row(std::string& out, const sim::SimSample& s) {
  const double values[] = {s.time_s,           s.chamber_temp_c,   s.case_temp_c,  s.freq_hz,
                           s.rate_dph,         s.resonator_temp_c, s.true_case_temp_c,
                           s.true_freq_hz,     s.true_bias_dph,    s.true_rate_dph};
  bool first = true;
  for (double v : values) {
    if (!first) out.push_back(',');
    first = false;
    io::append_number(out, v);
  }
  out.push_back('\n');
}

// The extended scenarios (rate tables, die sensors, °/s, several axes): their
// columns from sim::simulate_table, the same number format.
std::size_t write_table(const sim::Scenario& scenario, std::uint64_t seed, const std::string& path) {
  const sim::SimTable t = sim::simulate_table(scenario, seed);
  io::OutputFile out(path);
  std::string header;
  for (std::size_t c = 0; c < t.names.size(); ++c) header += (c ? "," : "") + t.names[c];
  out.write(header + "\n");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    std::string& b = out.buffer();
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      if (c) b.push_back(',');
      io::append_number(b, t.columns[c][i]);
    }
    b.push_back('\n');
    out.flush_if_large();
  }
  out.commit();
  return t.rows();
}

std::size_t write_simulation(const sim::Scenario& scenario, std::uint64_t seed, const std::string& path) {
  if (scenario.extended()) return write_table(scenario, seed, path);
  io::OutputFile out(path);
  out.write(sim_csv_header());
  sim::GyroSimulator simulator(scenario, seed);
  sim::SimSample s;
  std::size_t rows = 0;
  while (simulator.next(s)) {
    append_sim_row(out.buffer(), s);
    out.flush_if_large();
    ++rows;
  }
  out.commit();
  return rows;
}

std::size_t write_simulation_ulog(const sim::Scenario& scenario, std::uint64_t seed, const std::string& path) {
  const sim::SimTable t = sim::simulate_table(scenario, seed);
  const std::vector<std::string> axes = sim::axis_names(scenario);
  if (axes.size() > 3)
    throw RequestError(fmt::format("simulate: scenario {} has {} axes; sensor_gyro holds x, y, z", scenario.name, axes.size()));
  const std::string u(core::suffix(scenario.rate_unit));
  // rad/s as PX4 logs it (core/rate_unit.hpp's table).
  const double to_rad_s = core::conversion_factor(scenario.rate_unit, core::RateUnit::rad_per_s);
  std::vector<std::span<const double>> rate;
  for (const std::string& a : axes) rate.push_back(t.column("rate" + (a.empty() ? "" : "_" + a) + "_" + u));
  const bool die = scenario.gyro.die_sensor.enabled;
  const std::span<const double> time_s = t.column("time_s"), temp_c = t.column(die ? "die_temp_c" : "case_temp_c");

  io::UlogWriter w(0);
  w.info("ver_hw", "RESOTHERM_SIM");
  w.info("sys_name", "resotherm simulate");
  w.info("resotherm_scenario", scenario.name);
  w.info("resotherm_seed", std::to_string(seed));
  using io::UlogType;
  const auto gyro = w.add_topic("sensor_gyro", {{UlogType::uint64, "timestamp"}, {UlogType::uint32, "device_id"},
                                                {UlogType::float32, "x"}, {UlogType::float32, "y"},
                                                {UlogType::float32, "z"}, {UlogType::float32, "temperature"}});
  std::vector<io::UlogFieldSpec> all = {{UlogType::uint64, "timestamp"}};
  for (const std::string& n : t.names) all.push_back({UlogType::float64, n});
  const auto truth = w.add_topic("resotherm_sim", all);
  io::OutputFile out(path);
  std::vector<double> row(all.size());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double timestamp_us = std::round(time_s[i] * 1e6);
    const double g[] = {timestamp_us,
                        static_cast<double>(simulated_device_id),
                        rate[0][i] * to_rad_s,
                        rate.size() > 1 ? rate[1][i] * to_rad_s : 0.0,
                        rate.size() > 2 ? rate[2][i] * to_rad_s : 0.0,
                        temp_c[i]};
    w.data(gyro, g);
    row[0] = timestamp_us;
    for (std::size_t c = 0; c < t.columns.size(); ++c) row[c + 1] = t.columns[c][i];
    w.data(truth, row);
    out.buffer() += w.take_bytes();
    out.flush_if_large();
  }
  out.buffer() += w.take_bytes();
  out.commit();
  return t.rows();
}

sim::Scenario resolve_scenario(const std::string& name, const std::string& profile_path, double duration_s,
                               double rate_hz, const std::string& profile_delimiter) {
  auto found = sim::find_scenario(name);
  if (!found) {
    std::string known;
    for (const auto& n : sim::scenario_names()) known += fmt::format("{}{}", known.empty() ? "" : ", ", n);
    throw RequestError(fmt::format("unknown scenario '{}' (known: {})", name, known));
  }
  sim::Scenario s = std::move(*found);
  if (!profile_path.empty()) {
    const char delimiter = io::delimiter_option(profile_delimiter);
    const io::ColumnTable t = io::read_columns(profile_path, {"time_s", "temp_c"},
                                               {.increasing = "time_s", .min_rows = 2, .delimiter = delimiter});
    std::vector<sim::ProfilePoint> points;
    for (std::size_t i = 0; i < t.rows(); ++i) {
      // The simulated cells would overflow (1e300 °C wrote -nan and -inf).
      if (!(t.values[1][i] > -273.15 && t.values[1][i] <= 1000.0))
        throw io::cell_error(profile_path, delimiter, i, t.line_numbers, "temp_c",
                             fmt::format("{} °C is not a chamber temperature (above -273.15, at most 1000 °C)",
                                         t.values[1][i]));
      points.push_back({t.values[0][i], t.values[1][i]});
    }
    if (points.front().time_s != 0.0)
      throw io::cell_error(profile_path, delimiter, 0, t.line_numbers, "time_s",
                           "a chamber profile must start at time_s = 0");
    sim::ChamberProfile profile(std::move(points));
    if (const char* why = profile.problem()) throw io::DataError(fmt::format("{}: {}", profile_path, why));
    s = sim::with_profile(std::move(s), std::move(profile), profile_path);
  }
  if (duration_s > 0.0) s.duration_s = duration_s;
  if (rate_hz > 0.0) s.rate_hz = rate_hz;
  if (!(s.duration_s * s.rate_hz < 1e8))
    throw RequestError("duration x rate gives more than 1e8 samples");
  return s;
}

std::string simulate(const SimulateRequest& r) {
  if (r.scenario.empty()) throw RequestError("simulate: --scenario is required (see --list)");
  if (r.out.empty()) throw RequestError("simulate: --out is required");
  io::check_output_not_input(r.out, {r.profile});
  const sim::Scenario s = resolve_scenario(r.scenario, r.profile, r.duration_s, r.rate_hz, r.delimiter);
  const bool ulog = r.format == "ulog" || (r.format.empty() && r.out.size() > 4 && r.out.ends_with(".ulg"));
  if (!r.format.empty() && r.format != "ulog" && r.format != "csv")
    throw RequestError(fmt::format("simulate: --format '{}': expected csv or ulog", r.format));
  if (r.lot > 0) {
    if (ulog) throw RequestError("simulate --lot writes CSV logs: --format ulog is for one log");
    if (r.out == "-") throw RequestError("simulate --lot: --out is a folder");
    LotRequest lot{.scenario = s, .units = r.lot, .seed = r.seed, .outliers = r.outliers,
                   .outlier_k_factor = r.outlier_k_factor, .out_dir = r.out};
    const std::size_t units = write_lot(lot).size();
    return fmt::format("simulate: lot of {} units, scenario {}, lot seed {} -> {}/ (truth in lot_truth.json)", units,
                       s.name, r.seed, r.out);
  }
  if (!r.outliers.empty()) throw RequestError("simulate: --lot-outlier needs --lot");
  const std::size_t rows = ulog ? write_simulation_ulog(s, r.seed, r.out) : write_simulation(s, r.seed, r.out);
  if (r.out == "-") return {};
  return fmt::format("simulate: {} rows, {} s at {} Hz, scenario {}, seed {} -> {}", rows,
                     io::format_number(s.duration_s), io::format_number(s.rate_hz), s.name, r.seed, r.out);
}

std::string scenario_list_text() {
  std::string out;
  for (const auto& name : sim::scenario_names()) {
    const sim::Scenario s = *sim::find_scenario(name);
    out += fmt::format("{}\n  {}\n", s.name, s.description);
    for (const auto& p : sim::describe(s))
      out += fmt::format("    {:<26} {:>14.8g} {:<20} {}\n", p.name, p.value, p.unit, p.source);
    out += "    chamber profile (time_s, temp_c), linear between points:";
    for (const auto& pt : s.chamber.points()) out += fmt::format(" ({:g}, {:g})", pt.time_s, pt.temp_c);
    out += "\n\n";
  }
  return out + "Every value and why it has it: docs/simulator.md\n";
}

}  // namespace resotherm::workflow
