// resotherm demo: the seed paper's experiment end to end on the simulator.
#include <fmt/core.h>

#include <memory>

#include "command.hpp"
#include "finite_option.hpp"
#include "resotherm/workflow/demo.hpp"

namespace resotherm::app {

void add_demo_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<workflow::DemoArgs>();
  auto* sub = app.add_subcommand(
      "demo",
      "The seed paper's experiment end to end on the simulator: simulate the chamber test "
      "(paper-chamber) and the 6 h static test (paper-static), calibrate, compensate, measure the "
      "bias stability before and after, and print the result beside the paper's numbers. Also "
      "compensates a changing ambient (ambient-swing) and a power-on (power-on) three ways: from the "
      "frequency (sensorless), from a case sensor and from the true resonator temperature (ideal). "
      "Writes DIR/summary.json, DIR/model.json and the CSVs it made.");
  sub->add_option("--out", args->out_dir, "Output folder")->capture_default_str();
  sub->add_option("--seed", args->seed, "Seed of the first scenario (the others use seed+1, +2, +3)")
      ->capture_default_str();
  sub->add_option("--tau", args->tau_s, "Bias stability window, s")->capture_default_str()->check(finite_positive);
  sub->add_option("--bias-order", args->bias_order, "Bias polynomial order (the paper's is 2)")
      ->capture_default_str()
      ->check(CLI::Range(1, 4));
  sub->footer("Example:\n  resotherm demo --out demo-out   (what `make demo` runs)");
  on_run(sub, run, [args] {
    const workflow::DemoResult r = workflow::run_demo(*args);
    fmt::print("{}", r.table);
    return exit_ok;
  });
}

}  // namespace resotherm::app
