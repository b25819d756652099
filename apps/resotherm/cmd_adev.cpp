// resotherm adev: the Allan family of a rate column (NIST SP 1065).
#include <fmt/core.h>

#include <nlohmann/json.hpp>
#include <chrono>
#include <optional>

#include "adev_uncertainty.hpp"
#include "command.hpp"
#include "rate_record.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/io/data_error.hpp"

namespace resotherm::app {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct AdevArgs {
  RateSource source;  // --input, --col, --time-col | --rate-hz, --unit
  std::string taus = "octave";
  bool timings = false;
  std::string stat = "oadev";
  bool json = false;
  double confidence = analysis::stable32_confidence;
};

analysis::Statistic parse_stat(const std::string& s) {
  using analysis::Statistic;
  for (Statistic st : {Statistic::adev, Statistic::oadev, Statistic::mdev, Statistic::hdev, Statistic::tdev})
    if (analysis::name(st) == s) return st;
  throw UsageError("--stat must be oadev, mdev, hdev, tdev or adev, not '" + s + "'");
}

const char* long_name(analysis::Statistic s) {
  switch (s) {
    case analysis::Statistic::adev: return "Allan deviation (non-overlapping)";
    case analysis::Statistic::oadev: return "overlapping Allan deviation";
    case analysis::Statistic::mdev: return "modified Allan deviation";
    case analysis::Statistic::hdev: return "overlapping Hadamard deviation";
    case analysis::Statistic::tdev: return "time deviation";
  }
  return "";
}

std::string deviation_unit(const RateRecord& r, analysis::Statistic s) {
  if (s == analysis::Statistic::tdev) return r.unit.empty() ? "s × column unit" : r.unit + "·s";
  return r.unit_label();
}

int run_adev(const AdevArgs& a) {
  const analysis::Statistic stat = parse_stat(a.stat);
  if (!(a.confidence > 0 && a.confidence < 1)) throw UsageError("--confidence must be in (0, 1)");
  analysis::TauSpec spec;
  try {
    spec = analysis::parse_tau_spec(a.taus);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--taus: ") + e.what());
  }
  const auto t_read = std::chrono::steady_clock::now();
  RateRecord rec = read_rate_record(a.source);  // not const: centring takes rec.y's storage
  require_varying(rec);
  const double read_s = seconds_since(t_read);
  const nlohmann::json provenance = provenance_json(rec);  // while rec.y still holds the samples
  const auto t_compute = std::chrono::steady_clock::now();
  const std::size_t n = rec.y.size();
  std::vector<std::size_t> m;
  try {
    m = analysis::averaging_factors(spec, stat, n, rec.tau0_s);
  } catch (const std::invalid_argument& e) {
    throw io::DataError(a.source.input + ": " + e.what());
  }
  auto t_step = std::chrono::steady_clock::now();
  const auto lap = [&t_step] {
    const double s = seconds_since(t_step);
    t_step = std::chrono::steady_clock::now();
    return s;
  };
  const analysis::CentredPhase phase = analysis::centred_phase(std::move(rec.y), rec.tau0_s);
  const double centre_s = lap();
  const analysis::DeviationResult r = analysis::deviation(stat, phase, m);
  const double deviation_s = lap();
  // Noise type per τ from block means of the same sums (no copy of the record).
  std::vector<analysis::NoiseEstimate> noise = identify_adev_noise(phase, stat, m);
  const double noise_s = lap();
  const AdevUncertainty unc = adev_uncertainty(std::move(noise), r, n, a.confidence);
  const double intervals_s = lap();
  const std::string unit = deviation_unit(rec, stat);
  const std::string sname(analysis::name(stat));
  if (a.timings)
    fmt::print(stderr,
               "resotherm adev: read {:.3f} s, compute {:.3f} s (wall; centring {:.3f}, deviations {:.3f}, "
               "noise id {:.3f}, edf + intervals + noise parameters {:.3f})\n",
               read_s, seconds_since(t_compute), centre_s, deviation_s, noise_s, intervals_s);

  if (a.json) {
    nlohmann::json j = provenance;
    j["stat"] = sname;
    j["statistic"] = long_name(stat);
    j["mean"] = phase.mean;
    j["taus"] = a.taus;
    j["tau_s"] = r.tau_s;
    j["m"] = r.m;
    j["n_terms"] = r.n_terms;
    j["deviation"] = r.deviation;
    j[sname] = r.deviation;
    j["adev"] = r.deviation;  // design §5 contract key: the chosen statistic's σ(τ)
    j["units"] = {{"tau_s", "s"}, {"deviation", unit}, {"mean", rec.unit_label()},
                  {"ci_low", unit}, {"ci_high", unit}};
    add_uncertainty_json(j, unc, rec.unit);
    fmt::print("{}\n", io::json_text(j));
    return exit_ok;
  }
  fmt::print("{} ({}) of column '{}' in {}\n", long_name(stat), sname, a.source.column, a.source.input);
  fmt::print("{} samples, tau0 = {:.6g} s (from {}), mean = {:.9g} {}\n", n, rec.tau0_s, rec.tau0_source,
             phase.mean, rec.unit);
  fmt::print("{:>14}  {:>10}  {:>12}  {:>14}  {:>5}  {:>10}  {:>12}  {:>12}\n", "tau_s", "m", "n_terms",
             sname + (unit.empty() ? "" : "_" + unit), "alpha", "edf", "ci_low", "ci_high");
  for (std::size_t i = 0; i < r.m.size(); ++i)
    fmt::print("{:>14.6g}  {:>10}  {:>12}  {:>14.6e}  {:>5}  {:>10.4g}  {:>12.5e}  {:>12.5e}\n", r.tau_s[i], r.m[i],
               r.n_terms[i], r.deviation[i], unc.noise[i].alpha, unc.ci.edf[i], unc.ci.ci_low[i], unc.ci.ci_high[i]);
  fmt::print("alpha: noise type S_y ~ f^alpha (lag-1 ACF; B1/R(n) under 30 averages); ci: {:g} confidence "
             "(edf by Greenhall & Riley 2003)\n",
             unc.ci.confidence);
  fmt::print("{}", noise_parameter_text(unc, rec.unit));
  return exit_ok;
}

}  // namespace

void add_adev_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<AdevArgs>();
  auto* sub = app.add_subcommand(
      "adev",
      "Allan-family deviations of a rate column (NIST SP 1065): overlapping Allan (default), modified\n"
      "Allan, overlapping Hadamard, time deviation, or the standard non-overlapping Allan deviation.\n"
      "Values are in the column's unit (tdev: unit × s); tau in s. The sample interval comes from a\n"
      "regular time column (a gap or jitter > 1 % of the median step is refused) or --rate-hz.\n"
      "Each tau also gets its power-law noise type alpha (lag-1 autocorrelation), the equivalent degrees\n"
      "of freedom (Greenhall & Riley) and a chi-squared confidence interval; oadev/adev curves also the\n"
      "IEEE Std 952 noise parameters (Q, N, B, K, R) with the tau range each was read from.");
  add_rate_source_options(*sub, args->source);
  sub->add_option("--taus", args->taus,
                  "octave (m = 1,2,4,…), decade (1,2,4,10,…), dense[:N] (N per decade, 10), all (every m), "
                  "or a list of tau in s: 1,10,100 (all: O(N log^2 N) for oadev/hdev/adev, O(N^2) for mdev/tdev)")
      ->capture_default_str();
  sub->add_flag("--timings", args->timings, "print the read and compute times (wall) on stderr");
  sub->add_option("--stat", args->stat, "oadev | mdev | hdev | tdev | adev")->capture_default_str();
  sub->add_option("--confidence", args->confidence,
                  "confidence of the chi-squared interval ci_low..ci_high (default erf(1/sqrt 2), ±1 sigma: what Stable32's 0.683 is)")
      ->capture_default_str();
  sub->add_flag("--json", args->json,
                "JSON on stdout (keys tau_s, adev, m, n_terms, stat, units, alpha, edf, ci_low, ci_high, "
                "noise_parameters, ...)");
  sub->footer(
      "Grids go to m = N/4. Example:\n"
      "  resotherm adev --input run.csv --col rate_dph --time-col time_s --json\n"
      "  resotherm adev --input run.csv --col rate_dph --rate-hz 100 --stat mdev --taus dense:20");
  sub->callback([&run, args] { run = [args] { return run_adev(*args); }; });
}

}  // namespace resotherm::app
