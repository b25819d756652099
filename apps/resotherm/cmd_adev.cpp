// resotherm adev: the Allan family of a rate column (NIST SP 1065).
#include <fmt/core.h>

#include <filesystem>
#include <optional>

#include "command.hpp"
#include "finite_option.hpp"
#include "rate_options.hpp"
#include "ulog_option.hpp"
#include "resotherm/report/gnuplot_figure.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/allan_analysis.hpp"
#include "resotherm/workflow/dynamic_allan.hpp"

namespace resotherm::app {

void add_adev_command(CLI::App& app, Runner& run) {
  struct AdevArgs {
    workflow::AllanRequest request;  // every option but these two
    bool timings = false;
    bool json = false;
    bool dynamic = false;
    double window_s = 0;
    std::optional<double> step_s;
    std::string figure_dir;
  };
  auto args = std::make_shared<AdevArgs>();
  auto* sub = app.add_subcommand(
      "adev",
      "Allan-family deviations of a rate column (NIST SP 1065): overlapping Allan (default), modified\n"
      "Allan, time deviation, the standard non-overlapping Allan deviation, Hadamard (hdev: non-overlapping,\n"
      "as in Stable32 and allantools; ohdev: overlapping, what hdev was before), parabolic (pdev), and the\n"
      "time interval errors mtie and tierms (NIST SP 1065: of the phase/angle itself, frequency offset\n"
      "included; allantools removes the mean frequency of rate data first, resotherm.allantools too).\n"
      "Values are in the column's unit (tdev, mtie, tierms: unit × s); tau in s. With --kind angle the\n"
      "column is the angle (phase; N + 1 points give N rates (x[i+1]-x[i])/tau0, unit/s; tdev, mtie,\n"
      "tierms then in the column's unit). The sample interval comes from a\n"
      "regular time column (a gap or jitter > 1 % of the median step is refused; --missing skip fills gaps of\n"
      "whole steps with missing samples) or --rate-hz.\n"
      "Each tau also gets its power-law noise type alpha (lag-1 autocorrelation; white vs flicker PM by\n"
      "MVAR/AVAR), the equivalent degrees of freedom (Greenhall & Riley) and a chi-squared confidence\n"
      "interval; oadev/adev curves also the IEEE Std 952 noise parameters (Q, N, B, K, R) with the tau\n"
      "range each was read from.");
  add_rate_source_options(*sub, args->request.source);
  add_topic_option(*sub, args->request.source.topic);
  sub->get_option("--col")->description(
      "rate column; or several, a,b,c (one reading of the file; a name holding a comma in double quotes): a table "
      "each, or with --json an array of the one-column documents");
  add_taus_option(*sub, args->request.taus,
                  "octave (m = 1,2,4,…), decade (1,2,4,10,…), dense[:N] (N per decade, 10), all (every m), "
                  "or a list of tau in s: 1,10,100 (a tau off the sample grid is rounded to the nearest m, with a note; all: O(N log^2 N) for oadev/ohdev/tierms, O(N log N) for adev/hdev, O(N^2) for mdev/tdev/pdev/mtie/totdev/theo1/mtotdev/ttotdev/htotdev: about 2 min for mtotdev at 10^5 samples)");
  sub->add_flag("--timings", args->timings, "print the read and compute times (wall) on stderr");
  using analysis::Statistic;
  std::vector<Statistic> every;
  for (const auto& s : analysis::all_statistics) every.push_back(s.statistic);
  add_statistic_option(*sub, args->request.stat, every,
                       "hdev non-overlapping, ohdev overlapping; theo1: tau = 0.75 m tau0; gradev: gap-resistant "
                       "oadev, the one statistic for a record with missing samples, see --missing");
  add_choice_option(*sub, "--missing", args->request.source.skip_missing, Choices<bool>{{"error", false}, {"skip", true}},
                    "error: an empty or NaN cell in the column is an error (file:line:column), as is a gap in the time "
                    "column; skip: both are missing samples (a time step of k tau0, k >= 2 within 1 % of tau0, the "
                    "median step, is k - 1 of them) and only --stat gradev takes the record");
  add_choice_option(*sub, "--kind", args->request.kind,
                    Choices<workflow::InputKind>{{"rate", workflow::InputKind::rate}, {"angle", workflow::InputKind::angle}},
                    "rate: the column is the rate (fractional frequency, deg/h, ...); angle: its integral, the phase "
                    "(integrated gyro output, delta-angle sums)");
  sub->add_option("--confidence", args->request.confidence,
                  "confidence of the chi-squared interval ci_low..ci_high (default erf(1/sqrt 2), ±1 sigma: what Stable32's 0.683 is)")
      ->capture_default_str()
      ->check(open_unit_interval);
  sub->add_flag("--json", args->json,
                "JSON on stdout (keys tau_s, adev, m, n_terms, stat, units, alpha, edf, ci_low, ci_high, "
                "noise_parameters, ...)");
  sub->add_flag("--dynamic", args->dynamic,
                "dynamic Allan deviation: sigma(tau, t) of sliding windows (--window, --step), one row per window "
                "(Stable32's DAVAR; Galleani & Tavella 2009)");
  sub->add_option("--window", args->window_s, "--dynamic: window length, s (octave tau up to a quarter of it)");
  sub->add_option("--step", args->step_s, "--dynamic: step between windows, s (default: half the window)");
  sub->add_option("--figure", args->figure_dir,
                  "--dynamic: also draw sigma(tau, t) as a heat map into this folder (created): dynamic_adev.svg, its "
                  "gnuplot script and data (needs gnuplot)");
  sub->footer(
      "Grids go to m = N/4 (totdev N/2, mtotdev/ttotdev/htotdev N/3, theo1 N: as Stable32). pdev, mtie and\n"
      "tierms have no edf: edf, ci_low, ci_high are nan (null in JSON). The total family (totdev O(N) per\n"
      "tau; mtotdev, ttotdev, htotdev and theo1 O(N*m) per tau, theo1 over many tau from lag products)\n"
      "follows NIST SP 1065 5.2.11-15.\n"
      "Gaps (--missing skip): gradev (allantools' gradev) averages the overlapping Allan terms whose inputs are\n"
      "all present: with --kind rate the 2m samples a term spans, with --kind angle its three angle points;\n"
      "n_terms counts them (a tau without one: deviation nan). Without gaps gradev is oadev. alpha comes from\n"
      "the longest stretch without a gap; edf and intervals are nan (Greenhall & Riley's edf is a gap-free\n"
      "record's). Every other statistic refuses a record with a missing sample (exit 1), naming the first.\n"
      "Examples:\n"
      "  resotherm adev --input run.csv --col rate_dph --time-col time_s --json\n"
      "  resotherm adev --input run.csv --col rate_dph --rate-hz 100 --stat mdev --taus dense:20\n"
      "  resotherm adev --input run.csv --col rate_dph --rate-hz 100 --stat totdev --taus decade\n"
      "  resotherm adev --input clock.csv --col phase_s --rate-hz 1 --kind angle --stat mtie\n"
      "  resotherm adev --input run.csv --col rate_dph --time-col time_s --dynamic --window 600 --figure fig\n"
      "  resotherm adev --input gappy.csv --col rate_dph --time-col time_s --missing skip --stat gradev\n"
      "  resotherm adev --input warmup.ulg --topic sensor_gyro:1 --col x --unit radps");
  on_run(sub, run, [args] {
    if (args->dynamic) {
      workflow::DynamicAllanRequest request{args->request, args->window_s, args->step_s};
      if (args->window_s == 0) throw UsageError("--dynamic needs --window S (seconds)");
      const auto d = workflow::analyse_dynamic_allan(request);
      if (!args->figure_dir.empty()) {
        std::filesystem::create_directories(args->figure_dir);
        report::render_figures({workflow::dynamic_allan_figure(d)}, args->figure_dir);
      }
      fmt::print("{}", args->json ? workflow::dynamic_allan_json(d) : workflow::dynamic_allan_text(d));
      return exit_ok;
    }
    if (args->window_s != 0 || args->step_s) throw UsageError("--window and --step go with --dynamic");
    if (!args->figure_dir.empty()) throw UsageError("--figure goes with --dynamic");
    // Notes on stderr, so that a script's output is untouched; after the
    // work, so that an error stays one line.
    const auto o = workflow::allan_output(args->request, args->json, args->timings);
    for (const auto& m : o.messages) fmt::print(stderr, "resotherm adev: {}\n", text::terminal(m));
    fmt::print("{}", o.out);
    return exit_ok;
  });
}

}  // namespace resotherm::app
