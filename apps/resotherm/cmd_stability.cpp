// resotherm stability: bias and bias stability (GJB 2426A style).
#include <fmt/core.h>

#include "command.hpp"
#include "finite_option.hpp"
#include "rate_options.hpp"
#include "ulog_option.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/stability.hpp"

namespace resotherm::app {

void add_stability_command(CLI::App& app, Runner& run) {
  struct StabilityArgs {
    workflow::RateSource source;  // --input, --topic, --col, --time-col | --rate-hz, --unit
    double tau_s = 10.0;
    bool json = false;
  };
  auto args = std::make_shared<StabilityArgs>();
  auto* sub = app.add_subcommand(
      "stability",
      "Bias and bias stability of a rate column: the mean, and the 1 sigma (n-1) scatter of the means of\n"
      "consecutive non-overlapping windows of tau seconds (GJB 2426A style; tau = 10 s by default).\n"
      "Needs at least 2 windows.");
  add_rate_source_options(*sub, args->source);
  add_topic_option(*sub, args->source.topic);
  sub->add_option("--tau", args->tau_s, "window length, s")->capture_default_str()->check(finite_positive);
  sub->add_flag("--json", args->json, "JSON on stdout (keys mean, stability, tau_s, n_windows, ...)");
  sub->footer("Example:\n  resotherm stability --input run_comp.csv --col rate_comp --tau 10 --json");
  on_run(sub, run, [args] {
    auto& a = *args;
    const auto s = workflow::assess_stability(a.source, a.tau_s);
    for (const auto& note : s.record.notes) fmt::print(stderr, "resotherm stability: note: {}\n", text::terminal(note));
    fmt::print("{}", a.json ? workflow::stability_json(s) : workflow::stability_text(s));
    return exit_ok;
  });
}

}  // namespace resotherm::app
