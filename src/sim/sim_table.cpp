#include "resotherm/sim/sim_table.hpp"

#include <fmt/core.h>

#include <cmath>

#include "resotherm/error.hpp"
#include "resotherm/sim/gyro_simulator.hpp"

namespace resotherm::sim {

double RateTable::rate_dph(double time_s) const noexcept {
  if (rates_dph.empty() || !(segment_s > 0.0)) return 0.0;
  const auto k = static_cast<std::size_t>(std::floor(time_s / segment_s + 1e-9));
  return rates_dph[k % rates_dph.size()];
}

std::span<const double> SimTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
  throw RequestError(fmt::format("no simulated column '{}'", name));
}

std::vector<std::string> axis_names(const Scenario& s) {
  if (s.extra_axes.empty()) return {""};
  std::vector<std::string> n;
  const char* xyz[] = {"x", "y", "z"};
  for (std::size_t i = 0; i <= s.extra_axes.size(); ++i) n.push_back(i < 3 ? xyz[i] : "a" + std::to_string(i));
  return n;
}

SimTable simulate_table(const Scenario& scenario, std::uint64_t seed) {
  const std::vector<std::string> axes = axis_names(scenario);
  // °/h → the output unit (1/3600 written exactly for °/s).
  const double unit = scenario.rate_unit == core::RateUnit::deg_per_s
                          ? 1.0 / 3600.0
                          : core::conversion_factor(core::RateUnit::deg_per_h, scenario.rate_unit);
  if (unit == 0.0) throw RequestError(fmt::format("scenario {}: no rate unit for its rate columns", scenario.name));
  const std::string u(core::suffix(scenario.rate_unit));
  const bool table = !scenario.rate_table.rates_dph.empty();
  SimTable t;
  auto add = [&](const std::string& name) {
    t.names.push_back(name);
    t.columns.emplace_back();
    return t.columns.size() - 1;
  };
  const std::size_t c_time = add("time_s"), c_chamber = add("chamber_temp_c"), c_case = add("case_temp_c");
  struct AxisCols { std::size_t freq = SIZE_MAX, rate, die = SIZE_MAX, ref = SIZE_MAX, tfreq = SIZE_MAX, tbias, trate, tsf; };
  std::vector<AxisCols> ac(axes.size());
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string sfx = axes[a].empty() ? "" : "_" + axes[a];
    const GyroParameters& g = a == 0 ? scenario.gyro : scenario.extra_axes[a - 1];
    if (scenario.frequency_output && (a == 0 || !scenario.shared_frequency))
      ac[a].freq = add(scenario.shared_frequency ? "freq_hz" : "freq" + sfx + "_hz");
    ac[a].rate = add("rate" + sfx + "_" + u);
    if (a == 0 && g.die_sensor.enabled) ac[a].die = add("die_temp_c");
    if (a == 0 && table) ac[a].ref = add("ref_rate_" + u);
  }
  const std::size_t c_res = add("resonator_temp_c"), c_tcase = add("true_case_temp_c");
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string sfx = axes[a].empty() ? "" : "_" + axes[a];
    if (scenario.frequency_output) ac[a].tfreq = add("true_freq" + sfx + "_hz");
    ac[a].tbias = add("true_bias" + sfx + "_" + u);
    ac[a].trate = add("true_rate" + sfx + "_" + u);
    ac[a].tsf = add("true_scale_factor" + sfx + "_ppm");
  }
  const std::size_t c_trate = add("true_temp_rate_c_per_min");
  const std::size_t c_tdie = scenario.gyro.die_sensor.enabled ? add("true_die_temp_c") : SIZE_MAX;

  for (std::size_t a = 0; a < axes.size(); ++a) {
    Scenario one = scenario;
    one.extra_axes.clear();
    if (a > 0) one.gyro = scenario.extra_axes[a - 1];
    GyroSimulator sim(one, seed + a);
    const std::size_t n = sim.sample_count();
    for (auto& c : t.columns) c.reserve(n);
    SimSample s;
    while (sim.next(s)) {
      if (a == 0) {
        t.columns[c_time].push_back(s.time_s);
        t.columns[c_chamber].push_back(s.chamber_temp_c);
        t.columns[c_case].push_back(s.case_temp_c);
        t.columns[c_res].push_back(s.resonator_temp_c);
        t.columns[c_tcase].push_back(s.true_case_temp_c);
        t.columns[c_trate].push_back(s.true_temp_rate_c_per_min);
        if (c_tdie != SIZE_MAX) t.columns[c_tdie].push_back(s.true_die_temp_c);
      }
      const AxisCols& c = ac[a];
      if (c.freq != SIZE_MAX) t.columns[c.freq].push_back(s.freq_hz);
      t.columns[c.rate].push_back(s.rate_dph * unit);
      if (c.die != SIZE_MAX) t.columns[c.die].push_back(s.die_temp_c);
      if (c.ref != SIZE_MAX) t.columns[c.ref].push_back(s.ref_rate_dph * unit);
      if (c.tfreq != SIZE_MAX) t.columns[c.tfreq].push_back(s.true_freq_hz);
      t.columns[c.tbias].push_back(s.true_bias_dph * unit);
      t.columns[c.trate].push_back(s.true_rate_dph * unit);
      t.columns[c.tsf].push_back(1e6 * (s.true_scale_factor - 1.0));
    }
  }
  return t;
}

}  // namespace resotherm::sim
