#pragma once
// Equivalent degrees of freedom (edf) and χ² confidence intervals of the
// Allan family of deviations.
//
// edf: C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances
// based on finite differences", Proc. 35th PTTI (2003) — the algorithm of
// Stable32 and allantools (called "GR" below; equations and tables numbered
// as there). The simpler empirical formulas of NIST SP 1065 Table 5 (Howe,
// used by older Stable32 versions) are available as simple_edf().
//
// Interval: σ²·edf/σ_true² ~ χ²(edf), so the two-sided interval at
// confidence p is σ·sqrt(edf/χ²((1+p)/2)) ≤ σ_true ≤ σ·sqrt(edf/χ²((1−p)/2))
// (NIST SP 1065 eq. (45)). The χ² quantiles come from Boost.Math.
#include "resotherm/analysis/deviation.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace resotherm::analysis {

// Stable32's default confidence factor: it prints "0.683" but computes with
// ±1σ of a normal law, erf(1/√2) = 0.6826895 — with 0.683 our bounds at
// edf ≈ 3 differ from its by up to 5.6e-4 relative, with erf(1/√2) by
// 1.9e-4 (tests/analysis/confidence_test.cpp).
inline constexpr double stable32_confidence = 0.6826894921370859;

// One variance of the GR family: the d-th difference of phase, averaged over
// m samples, with stride and filter given by the two flags.
struct VarianceKind {
  int d = 2;                 // 2 Allan family, 3 Hadamard family (GR §2)
  bool overlapping = true;   // GR stride S = m (true) or S = 1 (false)
  bool modified = false;     // GR filter F = 1 (modified) or F = m (false)
};

// The kind behind each Statistic: adev (d 2, S 1, F m), oadev (d 2, S m,
// F m), mdev and tdev (d 2, S m, F 1), hdev (d 3, S 1, F m), ohdev (d 3,
// S m, F m). pdev, mtie and tierms have none in GR (nor in SP 1065): d = 0,
// and confidence_intervals() gives them NaN edf and bounds.
VarianceKind variance_kind(Statistic stat) noexcept;

// Equivalent degrees of freedom by GR's algorithm (§4, cases 1-4 with
// J_max = 100 and Tables 1-3) for integer power-law noise α ∈ [−4, 2]
// (S_y(f) ∝ f^α), averaging factor m ≥ 1 and n_phase phase points
// (= rate samples + 1). Requires α + 2d > 1 and n_phase > m·(d + 1/F):
// RequestError for α or d outside them, DataError for too few points. GR case 4 with K ≤ d (white PM,
// fewer than d+1 stride lengths) has a special formula in the paper that
// is not implemented: it falls back to the basic sum (eq. (10)) — exact
// by construction, GR's formulas only shorten it.
double equivalent_dof(VarianceKind kind, int alpha, std::size_t m, std::size_t n_phase);
double equivalent_dof(Statistic stat, int alpha, std::size_t m, std::size_t n_phase);

// NIST SP 1065 Table 5 (the empirical formulas, Howe et al. 1981, for the
// overlapping Allan variance): α ∈ {2, 1, 0, −1, −2}; n_phase phase points.
// EdfRange::sp1065 (the default) throws RequestError for another α and
// DataError for m ≥ n_phase/2, where the formulas no longer describe a variance.
// EdfRange::allantools is allantools' ci.edf_simple: the formulas at any
// m ≥ 1 as they come out (0, negative or NaN past N/2: a caller's χ²
// interval is then NaN), and N − 1 for an α outside the table.
enum class EdfRange { sp1065, allantools };
double simple_edf(int alpha, std::size_t m, std::size_t n_phase, EdfRange range = EdfRange::sp1065);

// Quantile of χ²(dof) at probability p ∈ (0, 1) (Boost.Math).
double chi2_quantile(double p, double dof);

struct ConfidenceInterval {
  double low = 0;   // lower bound of σ, the deviation's unit
  double high = 0;  // upper bound of σ
};

// Two-sided interval of σ with edf degrees of freedom at confidence p.
ConfidenceInterval chi2_interval(double sigma, double edf, double confidence = stable32_confidence);

// Intervals along a whole curve: α per τ (from identify_noise() or given),
// n_samples rate samples behind dev. α outside the valid range of the
// statistic (α + 2d ≤ 1) is clamped to the lowest valid one. The total
// family and Thêo1 take their edf from total_edf.hpp (NaN edf: NaN bounds).
struct ConfidenceCurve {
  double confidence = stable32_confidence;
  std::vector<double> edf;      // NaN where there is none (d = 0, or a formula's edf ≤ 0), with NaN bounds
  std::vector<double> ci_low;   // the deviation's unit
  std::vector<double> ci_high;
};
ConfidenceCurve confidence_intervals(const DeviationResult& dev, std::span<const int> alpha,
                                     std::size_t n_samples, double confidence = stable32_confidence);

}  // namespace resotherm::analysis
