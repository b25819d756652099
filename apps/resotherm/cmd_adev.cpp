// resotherm adev: the Allan family of a rate column (NIST SP 1065).
#include <fmt/core.h>

#include "command.hpp"
#include "rate_options.hpp"
#include "resotherm/workflow/allan_analysis.hpp"

namespace resotherm::app {
namespace {

struct AdevArgs {
  workflow::AllanRequest request;  // --input, --col, --time-col | --rate-hz, --unit, --taus, --confidence
  std::string stat = "oadev";
  std::string kind = "rate";
  std::string missing = "error";
  bool timings = false;
  bool json = false;
};

constexpr const char* stat_list =
    "oadev, adev, mdev, tdev, hdev, ohdev, pdev, mtie, tierms, totdev, mtotdev, ttotdev, htotdev, theo1 or gradev";

analysis::Statistic parse_stat(const std::string& s) {
  using analysis::Statistic;
  for (Statistic st : {Statistic::adev, Statistic::oadev, Statistic::mdev, Statistic::hdev, Statistic::tdev,
                       Statistic::ohdev, Statistic::pdev, Statistic::mtie, Statistic::tierms, Statistic::totdev,
                       Statistic::mtotdev, Statistic::ttotdev, Statistic::htotdev, Statistic::theo1, Statistic::gradev})
    if (analysis::name(st) == s) return st;
  throw UsageError(std::string("--stat must be ") + stat_list + ", not '" + s + "'");
}

int run_adev(AdevArgs a) {
  a.request.stat = parse_stat(a.stat);
  // hdev meant the overlapping Hadamard deviation before issue 13; it is now
  // Stable32's and allantools' (non-overlapping) one. Said on stderr, so that
  // a script's output is untouched and its user still learns of it.
  if (a.request.stat == analysis::Statistic::hdev)
    fmt::print(stderr,
               "resotherm adev: note: hdev is the non-overlapping Hadamard deviation (as in Stable32 and "
               "allantools); the overlapping one, which hdev was before, is --stat ohdev\n");
  if (a.kind == "rate") a.request.kind = workflow::InputKind::rate;
  else if (a.kind == "angle") a.request.kind = workflow::InputKind::angle;
  else throw UsageError("--kind must be rate or angle, not '" + a.kind + "'");
  if (a.missing != "error" && a.missing != "skip") throw UsageError("--missing must be error or skip, not '" + a.missing + "'");
  a.request.source.skip_missing = a.missing == "skip";
  if (!(a.request.confidence > 0 && a.request.confidence < 1)) throw UsageError("--confidence must be in (0, 1)");
  try {
    analysis::parse_tau_spec(a.request.taus);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--taus: ") + e.what());
  }
  const auto r = with_rate_source_advice([&] { return workflow::analyse_allan(a.request); });
  if (a.timings) {
    const auto& t = r.timings;
    fmt::print(stderr,
               "resotherm adev: read {:.3f} s, compute {:.3f} s (wall; centring {:.3f}, deviations {:.3f}, "
               "noise id {:.3f}, edf + intervals + noise parameters {:.3f})\n",
               t.read_s, t.compute_s, t.centre_s, t.deviation_s, t.noise_s, t.intervals_s);
  }
  if (a.json)  // (the text has the note in it)
    for (const auto& t : r.rounded_taus)
      fmt::print(stderr, "resotherm adev: note: tau {:g} s is off the sample grid: rounded to tau {:g} s\n", t.asked_s,
                 t.used_s);
  fmt::print("{}", a.json ? workflow::allan_json(r) : workflow::allan_text(r));
  return exit_ok;
}

}  // namespace

void add_adev_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<AdevArgs>();
  auto* sub = app.add_subcommand(
      "adev",
      "Allan-family deviations of a rate column (NIST SP 1065): overlapping Allan (default), modified\n"
      "Allan, time deviation, the standard non-overlapping Allan deviation, Hadamard (hdev: non-overlapping,\n"
      "as in Stable32 and allantools; ohdev: overlapping, what hdev was before), parabolic (pdev), and the\n"
      "time interval errors mtie and tierms (of the phase/angle itself, frequency offset included).\n"
      "Values are in the column's unit (tdev, mtie, tierms: unit × s); tau in s. With --kind angle the\n"
      "column is the angle (phase; N + 1 points give N rates (x[i+1]-x[i])/tau0, unit/s; tdev, mtie,\n"
      "tierms then in the column's unit). The sample interval comes from a\n"
      "regular time column (a gap or jitter > 1 % of the median step is refused; --missing skip fills gaps of\n"
      "whole steps with missing samples) or --rate-hz.\n"
      "Each tau also gets its power-law noise type alpha (lag-1 autocorrelation), the equivalent degrees\n"
      "of freedom (Greenhall & Riley) and a chi-squared confidence interval; oadev/adev curves also the\n"
      "IEEE Std 952 noise parameters (Q, N, B, K, R) with the tau range each was read from.");
  add_rate_source_options(*sub, args->request.source);
  sub->add_option("--taus", args->request.taus,
                  "octave (m = 1,2,4,…), decade (1,2,4,10,…), dense[:N] (N per decade, 10), all (every m), "
                  "or a list of tau in s: 1,10,100 (a tau off the sample grid is rounded to the nearest m, with a note; all: O(N log^2 N) for oadev/ohdev/tierms, O(N log N) for adev/hdev, O(N^2) for mdev/tdev/pdev/mtie)")
      ->capture_default_str();
  sub->add_flag("--timings", args->timings, "print the read and compute times (wall) on stderr");
  sub->add_option("--stat", args->stat,
                  "oadev | adev | mdev | tdev | hdev (non-overlapping) | ohdev (overlapping) | pdev | mtie | tierms | "
                  "totdev | mtotdev | ttotdev | htotdev | theo1 (theo1: tau = 0.75 m tau0) | gradev (gap-resistant "
                  "oadev: the one statistic for a record with missing samples, see --missing)")
      ->capture_default_str();
  sub->add_option("--missing", args->missing,
                  "error: an empty or NaN cell in the column is an error (file:line:column), as is a gap in the time "
                  "column; skip: both are missing samples (a time step of k tau0, k >= 2 within 1 % of tau0, the "
                  "median step, is k - 1 of them) and only --stat gradev takes the record")
      ->capture_default_str();
  sub->add_option("--kind", args->kind,
                  "rate: the column is the rate (fractional frequency, deg/h, ...); angle: its integral, the phase "
                  "(integrated gyro output, delta-angle sums)")
      ->capture_default_str();
  sub->add_option("--confidence", args->request.confidence,
                  "confidence of the chi-squared interval ci_low..ci_high (default erf(1/sqrt 2), ±1 sigma: what Stable32's 0.683 is)")
      ->capture_default_str();
  sub->add_flag("--json", args->json,
                "JSON on stdout (keys tau_s, adev, m, n_terms, stat, units, alpha, edf, ci_low, ci_high, "
                "noise_parameters, ...)");
  sub->footer(
      "Grids go to m = N/4 (totdev N/2, mtotdev/ttotdev/htotdev N/3, theo1 N: as Stable32). pdev, mtie, tierms\n"
      "and theo1 have no edf: edf, ci_low, ci_high are nan (null in JSON). The total family (totdev O(N) per\n"
      "tau; mtotdev, ttotdev, htotdev and theo1 O(N*m) per tau) follows NIST SP 1065 5.2.11-15.\n"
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
      "  resotherm adev --input gappy.csv --col rate_dph --time-col time_s --missing skip --stat gradev");
  sub->callback([&run, args] { run = [args] { return run_adev(*args); }; });
}

}  // namespace resotherm::app
