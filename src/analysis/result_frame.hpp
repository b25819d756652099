#pragma once
// Internal to the analysis module: a DeviationResult with its τ, m and term
// counts filled in and the deviations zero, for the statistic to compute.
#include <span>

#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/tau_grid.hpp"

namespace resotherm::analysis::detail {

inline DeviationResult result_frame(Statistic stat, std::size_t n_samples, double tau0_s,
                                    std::span<const std::size_t> m, Reach reach = Reach::standard) {
  DeviationResult r;
  r.statistic = stat;
  r.tau0_s = tau0_s;
  r.m.assign(m.begin(), m.end());
  r.tau_s.resize(m.size());
  r.n_terms.resize(m.size());
  r.deviation.assign(m.size(), 0.0);
  for (std::size_t i = 0; i < m.size(); ++i) {
    r.tau_s[i] = static_cast<double>(m[i]) * tau0_s;
    r.n_terms[i] = n_terms(stat, n_samples, m[i], reach);
  }
  return r;
}

inline DeviationResult result_frame(Statistic stat, const CentredPhase& phase, std::span<const std::size_t> m) {
  return result_frame(stat, phase.n_samples(), phase.tau0_s, m);
}

}  // namespace resotherm::analysis::detail
