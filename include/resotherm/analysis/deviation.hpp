#pragma once
// The Allan family of rate (frequency-type) samples y[0..N) taken every
// tau0_s: one signature for all, named after the standard quantities
// (NIST SP 1065, Riley 2008). Results carry the number of terms per τ.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace resotherm::analysis {

enum class Statistic {
  adev,   // standard (non-overlapping) Allan deviation, SP 1065 eq. (6)
  oadev,  // overlapping Allan deviation, SP 1065 eq. (10)
  mdev,   // modified Allan deviation, SP 1065 eq. (14)
  hdev,   // Hadamard deviation (non-overlapping, as Stable32's and allantools' hdev), SP 1065 eq. (17)
  tdev,   // time deviation, SP 1065 eq. (15): τ/√3 · MDEV (unit: the rate's unit × s)
  // The total family and Thêo1 (total_deviation.hpp, theo1.hpp):
  totdev,   // total deviation, SP 1065 eq. (25), reflected phase
  mtotdev,  // modified total deviation, SP 1065 eq. (27)
  ttotdev,  // time total deviation, SP 1065 §5.2.13: τ/√3 · MTOTDEV (unit × s)
  htotdev,  // Hadamard total deviation, SP 1065 §5.2.14 (m = 1: overlapping HDEV, as Stable32)
  theo1,    // Thêo1, SP 1065 §5.2.15 (τ = 0.75·m·τ0, m even ≥ 10)
  ohdev,  // overlapping Hadamard deviation, SP 1065 eq. (18) (`hdev` is the non-overlapping one)
  pdev,   // parabolic deviation (Vernotte et al. 2015; allantools pdev); = mdev at m = 1
  mtie,   // maximum time interval error, SP 1065 §5.2.16 (unit: the rate's unit × s)
  tierms,  // time interval error, rms, SP 1065 §5.2.17 (unit: the rate's unit × s)
  gradev   // gap-resistant overlapping Allan deviation (allantools' gradev): oadev over the terms
           // whose samples are all present (gap_resistant_deviation.hpp); = oadev without gaps
};

// One row per statistic: the whole list, in the order the CLI offers them
// (`adev --stat`, the default first). Everything that names, lists or parses
// statistics (the CLI, the report's --stat, Python) reads this table.
struct StatisticInfo {
  Statistic statistic;
  std::string_view name;       // adev --stat, Python's stat=, allantools' function name
  std::string_view long_name;  // as the text and JSON outputs print it
  std::string_view citation;   // where it is defined
  bool time_interval_error;    // a statistic of the phase x itself (mtie, tierms), not of its differences
  bool unit_times_s;           // σ in the rate's unit × s (tdev, ttotdev, mtie, tierms)
};

inline constexpr StatisticInfo all_statistics[] = {
    {Statistic::oadev, "oadev", "overlapping Allan deviation", "NIST SP 1065 eq. (10)", false, false},
    {Statistic::adev, "adev", "Allan deviation (non-overlapping)", "NIST SP 1065 eq. (6)", false, false},
    {Statistic::mdev, "mdev", "modified Allan deviation", "NIST SP 1065 eq. (14)", false, false},
    {Statistic::tdev, "tdev", "time deviation", "NIST SP 1065 eq. (15): τ/√3 · MDEV", false, true},
    {Statistic::hdev, "hdev", "Hadamard deviation (non-overlapping)",
     "NIST SP 1065 eq. (17), non-overlapping as Stable32's and allantools' hdev", false, false},
    {Statistic::ohdev, "ohdev", "overlapping Hadamard deviation", "NIST SP 1065 eq. (18)", false, false},
    {Statistic::pdev, "pdev", "parabolic deviation", "Vernotte et al. 2015 (allantools pdev); = mdev at m = 1", false,
     false},
    {Statistic::mtie, "mtie", "maximum time interval error", "NIST SP 1065 §5.2.16", true, true},
    {Statistic::tierms, "tierms", "time interval error, rms", "NIST SP 1065 §5.2.17", true, true},
    {Statistic::totdev, "totdev", "total deviation", "NIST SP 1065 eq. (25), reflected phase", false, false},
    {Statistic::mtotdev, "mtotdev", "modified total deviation", "NIST SP 1065 eq. (27)", false, false},
    {Statistic::ttotdev, "ttotdev", "time total deviation", "NIST SP 1065 §5.2.13: τ/√3 · MTOTDEV", false, true},
    {Statistic::htotdev, "htotdev", "Hadamard total deviation",
     "NIST SP 1065 §5.2.14 (m = 1: overlapping HDEV, as Stable32)", false, false},
    {Statistic::theo1, "theo1", "Theo1 deviation", "NIST SP 1065 §5.2.15 (τ = 0.75·m·τ0, m even ≥ 10)", false, false},
    {Statistic::gradev, "gradev", "gap-resistant overlapping Allan deviation",
     "allantools gradev: oadev over the terms whose samples are all present", false, false},
};

// The statistic's row of all_statistics (every Statistic has one: a test checks).
constexpr const StatisticInfo& statistic_info(Statistic stat) noexcept {
  for (const auto& s : all_statistics)
    if (s.statistic == stat) return s;
  return all_statistics[0];
}

// "oadev" and the like.
constexpr std::string_view name(Statistic stat) noexcept { return statistic_info(stat).name; }

// The statistic a name names (all_statistics' name), if any.
constexpr const StatisticInfo* statistic_named(std::string_view name) noexcept {
  for (const auto& s : all_statistics)
    if (s.name == name) return &s;
  return nullptr;
}

// The names of all_statistics joined by `separator`: "oadev, adev, ...".
std::string statistic_names(std::string_view separator);

// mtie and tierms: statistics of the phase x itself (the time interval
// error), unit × s, not of its differences; the frequency offset counts.
constexpr bool is_time_interval_error(Statistic stat) noexcept { return statistic_info(stat).time_interval_error; }

struct DeviationResult {
  Statistic statistic = Statistic::oadev;
  double tau0_s = 1.0;               // sample interval, s
  std::vector<std::size_t> m;        // averaging factors, τ = m·τ0
  std::vector<double> tau_s;         // τ, s
  std::vector<double> deviation;     // σ(τ), the rate's unit (tdev: unit × s)
  std::vector<std::size_t> n_terms;  // terms summed per τ (Stable32's '#')
};

}  // namespace resotherm::analysis
