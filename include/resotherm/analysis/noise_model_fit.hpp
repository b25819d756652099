#pragma once
// The gyro noise model fitted to a whole overlapping Allan variance curve,
// with the parameters' covariance: Allan variance linear regression (AVLR:
// J. Jurado, C. M. Schubert Kabban, J. Raquet, "A regression-based
// methodology to improve estimation of inertial sensor errors using Allan
// variance data", NAVIGATION 66(1), 2019). The IEEE Std 952-1997 Annex C
// terms add as variances (C.1), linear in their squared coefficients
// c = (Q², N², B², K², R²):
//   σ²(τ) = 3Q²/τ² + N²/τ + (2 ln2/π)·B² + K²τ/3 + R²τ²/2
// (C.2–C.6: quantisation, angle random walk, bias instability's flicker
// floor 0.664·B, rate random walk, rate ramp), τ in s and, for a rate in a
// unit u: Q in u·s, N in u·√s, B in u, K in u/√s, R in u/s.
//
// Estimator: generalised least squares with c ≥ 0, min (v − A c)ᵀ Σ⁻¹ (v − A c)
// over the measured variances v, solved exactly for five unknowns as the
// best of the non-negative least-squares solutions on every subset of the
// terms (the NNLS optimum is the unconstrained optimum on its support).
// Σ is the covariance of the AVAR estimates under the fitted model,
// recomputed from each fit (iterated reweighting, as AVLR does):
//   correlation: the large-record form of the covariance of two quadratic
//     forms of Gaussian noise, Cov(v̂_i, v̂_j) = (2/T)∫ S_y(f)²·|H_i(f)|²·|H_j(f)|² df
//     over (−1/2τ0, 1/2τ0), with S_y the model's two-sided rate PSD (IEEE 952
//     C.2–C.6, discrete forms for Q and K) and |H_m|² = 2 sin⁴(πfmτ0)/(m² sin²(πfτ0))
//     the overlapping Allan filter (the large-sample variance of a wavelet
//     variance estimate, D. B. Percival, "On estimation of the wavelet
//     variance", Biometrika 82(3), 1995, extended to two scales);
//   variances: 2·σ⁴_model(τ_i)/edf_i with edf_i from Greenhall & Riley
//     (confidence.hpp) for the power law of the term that dominates the model
//     at τ_i — exact near m ≈ N/4 where the large-record form is not.
// The covariance of ĉ is (Aᵀ Σ⁻¹ A)⁻¹ on the terms kept; the interval of a
// parameter X = √c is √ of the normal interval of c, clipped at 0.
#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

enum class NoiseTerm { quantization, angle_random_walk, bias_instability, rate_random_walk, rate_ramp };
inline constexpr std::size_t noise_term_count = 5;
inline constexpr std::array<NoiseTerm, noise_term_count> noise_terms{
    NoiseTerm::quantization, NoiseTerm::angle_random_walk, NoiseTerm::bias_instability, NoiseTerm::rate_random_walk,
    NoiseTerm::rate_ramp};

// "Q", "N", "B", "K", "R".
std::string_view symbol(NoiseTerm t) noexcept;
// "quantization", "angle_random_walk", ...
std::string_view name(NoiseTerm t) noexcept;
// Slope of log σ on log τ where the term alone holds: −1, −½, 0, +½, +1.
double log_slope(NoiseTerm t) noexcept;
// σ²(τ) of the term for a unit coefficient (c = X² = 1): 3/τ², 1/τ, 2ln2/π, τ/3, τ²/2.
double unit_allan_variance(NoiseTerm t, double tau_s) noexcept;

struct NoiseModelFitOptions {
  double confidence = 0.95;    // of the parameters' intervals
  int iterations = 8;          // reweighting passes (the fit converges in 3–5)
  double support_share = 0.5;  // a τ supports a term where the term holds this share of the model's variance
};

struct FittedNoiseTerm {
  bool fitted = false;        // coefficient > 0 in the fit
  double value = 0;           // X (the unit in NoiseModelFit's comment); 0 when not fitted
  double low = 0, high = 0;   // the interval at options.confidence
  double coefficient = 0;     // c = X², and its standard error from the fit's covariance
  double coefficient_sd = 0;
  // The τ points where the term holds ≥ support_share of the model's
  // variance: the range that supports it (points = 0: nowhere).
  std::size_t points = 0;
  double tau_min_s = 0, tau_max_s = 0;
};

struct NoiseModelFit {
  std::array<FittedNoiseTerm, noise_term_count> terms;  // in the order of noise_terms
  double confidence = 0.95;
  // Per curve point: the model's σ(τ), the edf used, the dominant term.
  std::vector<double> tau_s, measured_deviation, model_deviation, edf;
  std::vector<NoiseTerm> dominant;
  double chi2 = 0;        // generalised residual sum of squares at the solution
  std::size_t dof = 0;    // points − terms kept
  int iterations = 0;     // reweighting passes run
  // Correlation between the fitted coefficients of N and K (−1..1; 0 when either is not fitted).
  double correlation_n_k = 0;

  const FittedNoiseTerm& operator[](NoiseTerm t) const noexcept { return terms[static_cast<std::size_t>(t)]; }
};

// σ²(τ) of the model with coefficients c (in the order of noise_terms).
double model_allan_variance(const std::array<double, noise_term_count>& c, double tau_s) noexcept;

// The model fitted to an overlapping (or standard) Allan deviation curve of
// n_samples rate samples; every σ > 0, τ = m·τ0 ascending, at least 2 points
// (DataError otherwise; RequestError for a confidence outside (0, 1)). Terms whose coefficient would be
// negative are left out (fitted = false). With fewer points than terms the
// fit still runs; the subset search keeps at most as many terms as points.
NoiseModelFit fit_noise_model(const DeviationResult& allan, std::size_t n_samples,
                              const NoiseModelFitOptions& options = {});

// The curve's minimum: σ_min and its τ (the datasheets' "in-run bias
// stability"; IEEE 952's B is σ_min/0.664 where the floor is flat).
struct CurveMinimum {
  double sigma = 0;
  double tau_s = 0;
  std::size_t index = 0;
};
CurveMinimum curve_minimum(const DeviationResult& allan);

// Shortest record (s) whose octave curve, going to τ = T/4, would have
// three points where rate random walk of coefficient k_u_per_rts holds the
// support share over the other fitted terms (the crossover τ_c where
// K²τ/3 ≥ the rest, then T = 16·τ_c: points at τ_c, 2τ_c, 4τ_c ≤ T/4).
// Infinity if k is 0.
double record_needed_for_rate_random_walk_s(const NoiseModelFit& fit, double k_u_per_rts,
                                            double support_share = 0.5);

}  // namespace resotherm::analysis
