#include "rate_options.hpp"

#include "delimiter_option.hpp"
#include "resotherm/analysis/tau_grid.hpp"

namespace resotherm::app {

void add_rate_source_options(CLI::App& sub, workflow::RateSource& source) {
  sub.add_option("--input", source.input, "CSV file ('-' = stdin) or PX4 ULog (with --topic)")->required();
  sub.add_option("--col", source.column, "rate column")->capture_default_str();
  auto* t = sub.add_option("--time-col", source.time_col, "time column, s (default: time_s if present)");
  auto* h = sub.add_option("--rate-hz", source.rate_hz, "sample rate, Hz (instead of a time column)");
  t->excludes(h);
  sub.add_option("--time-jitter", source.time_jitter,
                 "a time step within this fraction of the median step is regular sampling (0.05: a 20 ms\n"
                 "clock with 1 ms jitter); the sample interval is the mean step")
      ->check(CLI::Range(1e-9, 0.49))
      ->capture_default_str();
  add_delimiter_option(sub, source.delimiter);
  // Any text: a spelling core/rate_unit.hpp knows is that unit, other text (LSB, mV) its description.
  sub.add_option_function<std::string>(
      "--unit", [&source](const std::string& text) { source.unit = model::rate_unit_label(text); },
      "unit of the column, e.g. dph (°/h: noise parameters also in °/√h, °/h/√h); default: the column "
      "name's suffix (dph, dps, degps, mdps, radps, rads, rad_s)");
}

CLI::Option* add_statistic_option(CLI::App& sub, analysis::Statistic& stat,
                                  const std::vector<analysis::Statistic>& stats, const std::string& notes) {
  Choices<analysis::Statistic> choices;
  std::string names;
  for (auto s : stats) {
    choices.emplace_back(std::string(analysis::name(s)), s);
    names += (names.empty() ? "" : " | ") + choices.back().first;
  }
  return add_choice_option(sub, "--stat", stat, std::move(choices), names + " (" + notes + ")");
}

CLI::Option* add_taus_option(CLI::App& sub, std::string& taus, const std::string& help) {
  auto grammar = [](const std::string& text) -> std::string {
    try {
      analysis::parse_tau_spec(text);
      return {};
    } catch (const RequestError& e) {
      const std::string why = e.what();  // "taus: ...": CLI11 names the option itself
      return why.rfind("taus: ", 0) == 0 ? why.substr(6) : why;
    }
  };
  return sub.add_option("--taus", taus, help)->check(CLI::Validator(grammar, "TAUS"))->capture_default_str();
}

}  // namespace resotherm::app
