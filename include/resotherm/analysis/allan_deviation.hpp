#pragma once
// The Allan family of rate samples y[0..N), τ0 apart, one signature for all
// (NIST SP 1065, Riley 2008; phase form with x = τ0·Σy). With S the centred
// running sum (centred_phase.hpp) and τ = m·τ0:
//   adev  σ²  = Σ_{i=0,m,2m..} (S[i+2m] − 2S[i+m] + S[i])² / (2m²·n)      eq. (6)
//   oadev σ²  = Σ_{i=0}^{n−1} (S[i+2m] − 2S[i+m] + S[i])² / (2m²·n)       eq. (10)
//   mdev  σ²  = Σ_{j=0}^{n−1} (Σ_{i=j}^{j+m−1} S[i+2m] − 2S[i+m] + S[i])² / (2m⁴·n)  eq. (14)
//   tdev  σ_x = τ/√3 · mdev                                                 eq. (15)
//   hdev, ohdev σ² = Σ_{i=0,m,2m.. | 0..n−1} (S[i+3m] − 3S[i+2m] + 3S[i+m] − S[i])² / (6m²·n)  eqs. (17), (18)
// n = n_terms (tau_grid.hpp). Units: the rate's unit (tdev: the rate's unit × s).
#include <cstddef>
#include <span>
#include <vector>

#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/tau_grid.hpp"

namespace resotherm::analysis {

struct DeviationOptions {
  // Worker threads over the averaging factors; 0 = std::thread::hardware_concurrency().
  unsigned threads = 0;
  // oadev and hdev at many factors (more than this many, e.g. --taus all):
  // the sums for m ≥ fft_from_m come from FFT lag products, O(N log² N) for
  // all of them, instead of O(N) each (all_tau_sums.hpp). Below it the direct
  // sum is kept: the FFT's rounding, relative to the result, grows like N/m.
  std::size_t fast_above_count = 64;
  std::size_t fft_from_m = 256;
  // totdev and theo1 beyond SP 1065's factors, as allantools (tau_grid.hpp).
  Reach reach = Reach::standard;
};

// σ(τ) at the given averaging factors (each 1 ≤ m ≤ max_averaging_factor at
// options.reach, with terms; DataError otherwise). gradev of a
// CentredPhase (which has no gaps) is oadev, labelled gradev.
DeviationResult deviation(Statistic stat, const CentredPhase& phase,
                          std::span<const std::size_t> m, const DeviationOptions& options = {});

// σ(τ) of phase data x[0..N] (N + 1 points τ0 apart, in the rate's unit × s;
// the rates are (x[i+1] − x[i])/τ0), as deviation(stat,
// centred_phase_of_phase(x, τ0), m, options) computes them, for adev, oadev,
// hdev, ohdev and gradev without forming S: their terms are second (third)
// differences, blind to the line S removes, taken of x itself and the sums
// scaled by 1/τ0². Each difference of two points is rounded to its own
// size, so a term is good to a few ulp of x's first differences at lag m:
// no coarser than x's own rounding, and no coarser than S's (which rounds
// x_k − x_0, the whole excursion). mdev/tdev: the prefix sums of that S,
// each S_k formed as it is summed (the same bits, no S stored). The other
// statistics, and oadev/ohdev on the FFT path: through the centred S.
// Precondition: x finite (a NaN or infinity makes σ NaN or infinite for
// oadev, ohdev, mdev and tdev, which use every point at every τ).
DeviationResult phase_deviation(Statistic stat, std::span<const double> x, double tau0_s,
                                std::span<const std::size_t> m, const DeviationOptions& options = {});

// Convenience: centre y, build the grid, compute.
DeviationResult deviation(Statistic stat, std::span<const double> y, double tau0_s,
                          const TauSpec& taus = {}, const DeviationOptions& options = {});

}  // namespace resotherm::analysis
