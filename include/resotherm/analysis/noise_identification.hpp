#pragma once
// Power-law noise identification per τ: the exponent α of S_y(f) ∝ f^α
// (2 white PM, 1 flicker PM, 0 white FM, −1 flicker FM, −2 random-walk FM,
// −3, −4 for the Hadamard family) from rate (frequency-type) samples.
//
// Main method: the lag-1 autocorrelation of W. J. Riley and C. A. Greenhall,
// "Power law noise identification using the lag 1 autocorrelation", Proc.
// 18th EFTF (2004) (as in Stable32 and allantools): average the rates in
// blocks of m, remove a linear drift, then difference d = 0, 1, ... times
// until δ = r1/(1 + r1) < 0.25 (r1 the lag-1 autocorrelation) or d = d_max;
// then α = −2(δ + d) (frequency data; eq. (5) of the paper with the
// phase-data offset of 2 removed), rounded: α_int = −round(2δ) − 2d.
// d_max = 1 for the Allan family (α ≥ −2), 2 for the Hadamard family (α ≥ −4)
// — one less than the paper's values for phase data, since the rates are
// already the first difference of phase.
//
// White against flicker PM, from the phase: where the ACF finds PM noise
// (α ≥ 1) at m ≥ 4, the ratio R(n) = MVAR/AVAR of the phase decides between
// them (method `lag1_rn`). The m-averaged rates are the differences of the
// phase decimated by m, and decimation folds flicker PM above the new
// Nyquist frequency into a white-PM floor, so the ACF's α of flicker PM
// drifts towards 2 as m grows (1.4–1.8 at m = 16…1024 on 2^16 Kasdin
// samples); R(n) keeps every sample and follows NIST SP 1065 Table 6's
// values for both types within a few per cent at every m (1/m for white PM,
// 0.39 at m = 4 falling to 0.11 at m = 4096 for flicker PM). R(n) is read at
// the power-of-two factor at or below m, once each (O(N) per octave, not per
// τ); at m = 2 the two types' R(n) differ by 3 %, too little to use.
//
// Fallback when fewer than 30 averaged points remain (the paper's limit):
// the B1 bias ratio (Barnes; NIST SP 1065 §5.2.5) B1 = s²/σ²_A of the
// averaged rates, compared to its expectation B1(N, μ) for each noise type
// at the geometric mean of neighbours, with the R(n) = MVAR/AVAR ratio to
// split white and flicker PM (which B1 cannot, both have μ = −2). This is
// what Stable32 does too (its exact rules there are not published; see the
// test for how far we agree). Below 8 averaged points the B1 expectations
// of neighbouring noise types lie within ±30 % of each other, less than the
// scatter of B1 itself, so nothing is identified: the estimate takes the α
// identified at the largest power-of-two factor with at least 8 points
// (method `neighbour`; on an octave grid, the nearest shorter τ). A fixed
// reference: a τ's α never depends on which other τ were asked for.
#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/analysis/deviation.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace resotherm::analysis {

enum class NoiseMethod { lag1_acf, lag1_rn, b1_ratio, neighbour };

// The method's name in outputs: lag1_acf, lag1_rn, b1_rn, neighbour.
const char* noise_method_name(NoiseMethod method) noexcept;

struct NoiseEstimate {
  std::size_t m = 1;        // averaging factor, τ = m·τ0
  int alpha = 0;            // identified α, an integer in the statistic's range
  double alpha_float = 0;   // lag-1 ACF: −2(δ + d) before rounding (also with R(n)); B1: = alpha
  int d = 0;                // lag-1 ACF: number of differences taken
  double delta = 0;         // lag-1 ACF: δ = r1/(1 + r1) after d differences
  NoiseMethod method = NoiseMethod::lag1_acf;
};

struct NoiseIdOptions {
  std::size_t min_acf_points = 30;  // fewer averaged points: B1 / R(n) instead (Riley & Greenhall §4)
  std::size_t min_b1_points = 8;    // fewer: the α at the largest 2^k factor with this many (see above)
  int d_max = 1;                    // 1: Allan family (α ≥ −2); 2: Hadamard family (α ≥ −4)
};

// Options matching a statistic (d_max from its family).
NoiseIdOptions noise_id_options(Statistic stat) noexcept;

// Lag-1 ACF estimate at one averaging factor, the ACF alone (no R(n)). Throws DataError
// when fewer than 3 averaged points remain (no ACF exists).
NoiseEstimate identify_noise_lag1(std::span<const double> rate, std::size_t m, int d_max = 1);

// B1 / R(n) estimate at one averaging factor (needs ≥ 4 averaged points,
// i.e. rate.size() ≥ 4m; throws DataError otherwise).
NoiseEstimate identify_noise_b1(std::span<const double> rate, std::size_t m, int alpha_min = -2);

// α per averaging factor with the fallbacks above.
std::vector<NoiseEstimate> identify_noise(std::span<const double> rate, std::span<const std::size_t> m,
                                          const NoiseIdOptions& options = {});

// The same from the centred running sums of the rates (what `adev` holds
// once the record is summed): block means are (S[(k+1)m] − S[km])/m, O(1)
// each, and every lag-1 τ is done in one sweep over the sums, split over
// the threads (the lag-1 moments of the series less a provisional drift
// line and of its differences; the exact line is then removed from the
// moments algebraically), without copying the record. Equal to the rate
// version up to rounding (tests: same α and d, δ to 1e-9).
std::vector<NoiseEstimate> identify_noise(const CentredPhase& phase, std::span<const std::size_t> m,
                                          const NoiseIdOptions& options = {});

// Just the α column for confidence_intervals().
std::vector<int> alphas(const std::vector<NoiseEstimate>& estimates);

}  // namespace resotherm::analysis
