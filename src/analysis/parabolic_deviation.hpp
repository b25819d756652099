#pragma once
// Internal to the analysis module: the parabolic deviation (PDEV; F.
// Vernotte, M. Lenczner, P.-Y. Bourgeois, E. Rubiola, "The parabolic
// variance (PVAR): a wavelet variance based on the least-square fit",
// IEEE UFFC 63 (2016) 611, arXiv:1506.05009; allantools' pdev). In phase
// x = τ0·S with M = N + 1 − 2m terms (N rate samples):
//   σ²_P(τ) = 72 Σ_{i<M} (Σ_{k<m} ((m−1)/2 − k)(x_{i+k} − x_{i+k+m}))² / (M m⁴ τ²),  m ≥ 2
//   σ²_P(τ0) = the Allan variance at m = 1 (the weights vanish there; allantools does the same).
#include <cstddef>

#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis::detail {

// Fills r.deviation for r.m (r.n_terms set by the caller); threads 0: as
// many as the work is worth (threads_for_terms).
void parabolic_deviations(const CentredPhase& phase, DeviationResult& r, unsigned threads);

}  // namespace resotherm::analysis::detail
