// resotherm simulate: a simulated gyro log (docs/simulator.md, docs/cli-contract.md).
#include <fmt/core.h>

#include "command.hpp"
#include "delimiter_option.hpp"
#include "finite_option.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/simulation.hpp"

namespace resotherm::app {

void add_simulate_command(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<workflow::SimulateRequest>();
  auto list = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("simulate",
                                 "Simulate a gyro log: eq. (6) frequency, eq. (12) bias, chamber -> case -> "
                                 "resonator lags with self-heating, ARW, bias instability, rate random walk, "
                                 "PLL and sensor readouts. Writes the default columns plus truth columns "
                                 "(resonator_temp_c, true_case_temp_c, true_freq_hz, true_bias_dph, "
                                 "true_rate_dph). Seeded: the same seed gives the same bytes.");
  sub->add_option("--scenario", opt->scenario, "Scenario name (see --list)");
  // NonNegativeNumber: CLI11 would wrap "-1" to 2^64 - 1 in a uint64.
  sub->add_option("--seed", opt->seed, "Random seed (0 .. 2^64 - 1)")->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_option("--out", opt->out, "Output CSV (- for stdout), or PX4 ULog when it ends in .ulg");
  sub->add_option("--format", opt->format,
                  "csv or ulog (default: ulog for an --out ending in .ulg). ulog: topic sensor_gyro as PX4 logs it "
                  "(timestamp us, device_id, x, y, z rad/s, temperature degC: the die sensor if the scenario has one, "
                  "else the case sensor) and topic resotherm_sim with every CSV column (docs/simulator.md)");
  sub->add_option("--profile", opt->profile,
                  "Chamber profile CSV with columns time_s,temp_c (starting at 0, linear between rows); "
                  "replaces the scenario's profile and sets the duration");
  sub->add_option("--duration", opt->duration_s, "Override the duration, s")->check(finite_positive);
  sub->add_option("--rate-hz", opt->rate_hz, "Override the sample rate, Hz")->check(finite_positive);
  sub->add_option("--lot", opt->lot,
                  "Simulate a production lot of N units with unit-to-unit spread (k 1.5 %, f0 0.5 Hz, bias "
                  "coefficients) into the folder --out: U001.csv ... and lot_truth.json")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--lot-outlier", opt->outliers, "Plant unit I (1-based) out of family: its k times --lot-outlier-k");
  sub->add_option("--lot-outlier-k", opt->outlier_k_factor, "Factor on a planted unit's k")
      ->capture_default_str()->check(finite_positive);
  add_delimiter_option(*sub, opt->delimiter, "--profile");
  sub->add_flag("--list", *list, "List the scenarios and their parameters (value, unit, source)");
  sub->footer(
      "Examples:\n"
      "  resotherm simulate --scenario paper-chamber --seed 1 --out chamber.csv\n"
      "  resotherm simulate --scenario paper-static --profile room.csv --out run.csv\n"
      "  resotherm simulate --scenario paper-chamber --lot 30 --lot-outlier 7 --seed 3 --out lot/\n"
      "  resotherm simulate --scenario mems-die-sensor --out warmup.ulg\n"
      "  resotherm simulate --list");
  on_run(sub, run, [opt, list] {
    if (*list) {
      fmt::print("{}", workflow::scenario_list_text());
      return exit_ok;
    }
    if (const std::string done = workflow::simulate(*opt); !done.empty()) fmt::print(stderr, "{}\n", text::terminal(done));
    return exit_ok;
  });
}

}  // namespace resotherm::app
