#pragma once
// The Allan family of rate (frequency-type) samples y[0..N) taken every
// tau0_s: one signature for all, named after the standard quantities
// (NIST SP 1065, Riley 2008). Results carry the number of terms per τ.
#include <cstddef>
#include <span>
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

std::string_view name(Statistic stat) noexcept;

// mtie and tierms: statistics of the phase x itself (the time interval
// error), unit × s, not of its differences; the frequency offset counts.
constexpr bool is_time_interval_error(Statistic stat) noexcept {
  return stat == Statistic::mtie || stat == Statistic::tierms;
}

struct DeviationResult {
  Statistic statistic = Statistic::oadev;
  double tau0_s = 1.0;               // sample interval, s
  std::vector<std::size_t> m;        // averaging factors, τ = m·τ0
  std::vector<double> tau_s;         // τ, s
  std::vector<double> deviation;     // σ(τ), the rate's unit (tdev: unit × s)
  std::vector<std::size_t> n_terms;  // terms summed per τ (Stable32's '#')
};

}  // namespace resotherm::analysis
