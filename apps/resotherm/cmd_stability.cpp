// resotherm stability: bias and bias stability (GJB 2426A style).
#include <fmt/core.h>

#include <nlohmann/json.hpp>
#include <optional>

#include "command.hpp"
#include "rate_record.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/io/data_error.hpp"

namespace resotherm::app {
namespace {

struct StabilityArgs {
  RateSource source;  // --input, --col, --time-col | --rate-hz, --unit
  double tau_s = 10.0;
  bool json = false;
};

int run_stability(const StabilityArgs& a) {
  if (!(a.tau_s > 0)) throw UsageError("--tau must be > 0 s");
  const RateRecord rec = read_rate_record(a.source);
  analysis::BiasStability b;
  try {
    b = analysis::bias_stability(rec.y, rec.tau0_s, {.tau_s = a.tau_s});
  } catch (const std::invalid_argument& e) {
    throw io::DataError(a.source.input + ": column '" + a.source.column + "': " + e.what());
  }
  const std::string unit = rec.unit_label();
  if (a.json) {
    nlohmann::json j = provenance_json(rec);
    j["mean"] = b.mean;
    j["stability"] = b.stability;
    j["tau_s"] = b.tau_s;
    j["n_windows"] = b.n_windows;
    j["samples_per_window"] = b.samples_per_window;
    j["units"] = {{"mean", unit}, {"stability", unit}, {"tau_s", "s"}};
    j["definition"] = "1 sigma (n-1) of the means of consecutive non-overlapping tau windows";
    fmt::print("{}\n", io::json_text(j));
    return exit_ok;
  }
  fmt::print("bias stability of column '{}' in {}\n", a.source.column, a.source.input);
  fmt::print("  bias (mean)      {:.9g} {}\n", b.mean, unit);
  fmt::print("  stability        {:.6g} {} (1 sigma, n-1, of {} non-overlapping tau = {:g} s averages)\n",
             b.stability, unit, b.n_windows, b.tau_s);
  fmt::print("  samples          {} at tau0 = {:.6g} s (from {}), {} per window\n", b.n_samples, rec.tau0_s,
             rec.tau0_source, b.samples_per_window);
  return exit_ok;
}

}  // namespace

void add_stability_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<StabilityArgs>();
  auto* sub = app.add_subcommand(
      "stability",
      "Bias and bias stability of a rate column: the mean, and the 1 sigma (n-1) scatter of the means of\n"
      "consecutive non-overlapping windows of tau seconds (GJB 2426A style; tau = 10 s by default).\n"
      "Needs at least 2 windows.");
  add_rate_source_options(*sub, args->source);
  sub->add_option("--tau", args->tau_s, "window length, s")->capture_default_str();
  sub->add_flag("--json", args->json, "JSON on stdout (keys mean, stability, tau_s, n_windows, ...)");
  sub->footer("Example:\n  resotherm stability --input run_comp.csv --col rate_comp --tau 10 --json");
  sub->callback([&run, args] { run = [args] { return run_stability(*args); }; });
}

}  // namespace resotherm::app
