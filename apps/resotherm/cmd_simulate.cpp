// resotherm simulate: a simulated gyro log (design §4, §5).
#include <fmt/core.h>

#include <cstdint>
#include <string>

#include "command.hpp"
#include "delimiter_option.hpp"
#include "finite_option.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/workflow/lot_simulation.hpp"
#include "resotherm/workflow/simulation.hpp"

namespace resotherm::app {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::uint64_t seed = 1;
  std::string out;
  std::string profile;
  std::string delimiter;
  double duration_s = 0.0;
  double rate_hz = 0.0;
  bool list = false;
  std::size_t lot = 0;                 // > 0: a lot of this many units into the folder --out
  std::vector<std::size_t> outliers;   // units planted out of family
  double outlier_k_factor = 1.10;
};

void print_scenarios() {
  for (const auto& name : sim::scenario_names()) {
    const sim::Scenario s = *sim::find_scenario(name);
    fmt::print("{}\n  {}\n", s.name, s.description);
    for (const auto& p : sim::describe(s))
      fmt::print("    {:<26} {:>14.8g} {:<20} {}\n", p.name, p.value, p.unit, p.source);
    std::string profile = "    chamber profile (time_s, temp_c), linear between points:";
    for (const auto& pt : s.chamber.points())
      profile += fmt::format(" ({:g}, {:g})", pt.time_s, pt.temp_c);
    fmt::print("{}\n\n", profile);
  }
  fmt::print("Every value and why it has it: docs/simulator.md\n");
}

}  // namespace

void add_simulate_command(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<SimulateOptions>();
  auto* sub = app.add_subcommand("simulate",
                                 "Simulate a gyro log: eq. (6) frequency, eq. (12) bias, chamber -> case -> "
                                 "resonator lags with self-heating, ARW, bias instability, rate random walk, "
                                 "PLL and sensor readouts. Writes the default columns plus truth columns "
                                 "(resonator_temp_c, true_case_temp_c, true_freq_hz, true_bias_dph, "
                                 "true_rate_dph). Seeded: the same seed gives the same bytes.");
  sub->add_option("--scenario", opt->scenario, "Scenario name (see --list)");
  // NonNegativeNumber: CLI11 would wrap "-1" to 2^64 - 1 in a uint64.
  sub->add_option("--seed", opt->seed, "Random seed (0 .. 2^64 - 1)")->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_option("--out", opt->out, "Output CSV (- for stdout)");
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
  sub->add_flag("--list", opt->list, "List the scenarios and their parameters (value, unit, source)");
  sub->footer(
      "Examples:\n"
      "  resotherm simulate --scenario paper-chamber --seed 1 --out chamber.csv\n"
      "  resotherm simulate --scenario paper-static --profile room.csv --out run.csv\n"
      "  resotherm simulate --scenario paper-chamber --lot 30 --lot-outlier 7 --seed 3 --out lot/\n"
      "  resotherm simulate --list");
  sub->callback([opt, &run] {
    run = [opt] {
      if (opt->list) {
        print_scenarios();
        return exit_ok;
      }
      if (opt->scenario.empty()) throw UsageError("simulate: --scenario is required (see --list)");
      if (opt->out.empty()) throw UsageError("simulate: --out is required");
      io::check_output_not_input(opt->out, {opt->profile});
      const sim::Scenario s = workflow::resolve_scenario(opt->scenario, opt->profile, opt->duration_s, opt->rate_hz,
                                                           opt->delimiter);
      if (opt->lot > 0) {
        if (opt->out == "-") throw UsageError("simulate --lot: --out is a folder");
        workflow::LotRequest req;
        req.scenario = s;
        req.units = opt->lot;
        req.seed = opt->seed;
        req.outliers = opt->outliers;
        req.outlier_k_factor = opt->outlier_k_factor;
        req.out_dir = opt->out;
        const auto truths = workflow::write_lot(req);
        fmt::print(stderr, "simulate: lot of {} units, scenario {}, lot seed {} -> {}/ (truth in lot_truth.json)\n",
                   truths.size(), s.name, opt->seed, opt->out);
        return exit_ok;
      }
      if (!opt->outliers.empty()) throw UsageError("simulate: --lot-outlier needs --lot");
      const std::size_t rows = workflow::write_simulation(s, opt->seed, opt->out);
      if (opt->out != "-")
        fmt::print(stderr, "simulate: {} rows, {} s at {} Hz, scenario {}, seed {} -> {}\n", rows,
                   io::format_number(s.duration_s), io::format_number(s.rate_hz), s.name, opt->seed, opt->out);
      return exit_ok;
    };
  });
}

}  // namespace resotherm::app
