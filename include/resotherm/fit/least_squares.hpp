#pragma once
// Linear least squares with the statistics a calibration engineer reads:
// coefficients, their standard errors, residual SD and R². Solved on centred,
// scaled variables by Householder QR with column pivoting (Eigen), never by
// normal equations; coefficients are reported in plain powers / original units.
//
// Method (docs/fit.md):
//  1. Each regressor is centred on its mid-range c and divided by a power of
//     two s ≥ its half-range (so u = (x − c)/s lies in [−1, 1]); without an
//     intercept nothing is centred (centring would add a constant term).
//     y is divided by a power of two (exact, changes no digit).
//  2. The scaled design Z is factored Z·P = Q·R (Householder, pivoted).
//  3. Iterative refinement of the augmented system r + Z·a = y, Zᵀ·r = 0
//     (Björck 1967): both residuals in long double, with the scaled basis
//     evaluated exactly from the original x, corrections through the same
//     QR (options.refinement_steps times). It undoes the rounding of Z and
//     converges for large residuals too (NIST Wampler5: 8 → 11.6 digits).
//  4. The scaled coefficients a are mapped to plain ones b = s_y·T·a in long
//     double; for a polynomial T is the binomial expansion of ((x − c)/s)^k.
//  5. Standard errors: se_j = s·‖row j of T·P·R⁻¹‖ with s the residual SD,
//     i.e. the diagonal of s²·T·(ZᵀZ)⁻¹·Tᵀ without forming (ZᵀZ)⁻¹.
//
// Condition threshold: the design counts as rank deficient when a pivoted
// R diagonal falls to rank_tolerance (1e-13) of the largest, i.e. when the
// scaled design's condition number exceeds about 1e13. The scaled Filip
// design (degree 10, NIST's hardest) has condition 4e4 (plain powers:
// 2e15), far from it; a repeated or constant column sits at about 1e16.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace resotherm::fit {

struct FitOptions {
  bool intercept = true;  // false: the model has no constant term (NIST NoInt1/2)
  // A column counts as dependent when its R diagonal, relative to the largest,
  // falls to or below this (scaled variables, so it is a relative threshold:
  // an estimate of 1/condition number of the scaled design).
  double rank_tolerance = 1e-13;
  // Steps of iterative refinement (step 4 above). One step reaches what
  // long double can give on every NIST StRD set; more steps add nothing
  // measurable (docs/fit.md); 0 turns it off (plain double-precision QR).
  int refinement_steps = 1;
};

enum class FitStatus {
  ok,
  too_few_points,  // fewer points than coefficients (or no residual degree of freedom where one is needed)
  rank_deficient,  // columns linearly dependent (e.g. a constant x, or order too high for distinct x)
  bad_input        // sizes differ, non-finite values
};

struct FitResult {
  FitStatus status = FitStatus::bad_input;
  std::string message;                // why, when status != ok; empty otherwise
  std::vector<double> coefficients;   // intercept first (if any), then ascending powers / each x
  std::vector<double> std_errors;     // same order; NaN when the dof is 0
  // s²·T·(ZᵀZ)⁻¹·Tᵀ, the coefficients' covariance (p × p; NaN when the dof is 0).
  std::vector<std::vector<double>> covariance;
  std::vector<double> residuals;      // y − ŷ, one per point
  std::vector<double> leverages;      // hat-matrix diagonal h_ii, one per point (0 ≤ h ≤ 1)
  double residual_sd = 0.0;           // sqrt(RSS / (n − p)); NaN when n == p
  double r_squared = 0.0;             // 1 − RSS/TSS (TSS about the mean; about 0 without intercept); NaN if TSS = 0
  std::size_t points = 0;             // n
  std::size_t parameters = 0;         // p
  std::size_t rank = 0;               // numerical rank found
  // When rank_deficient: indices (into coefficients) of the columns the
  // pivoted QR found to depend on the others.
  std::vector<std::size_t> dependent_columns;
  bool ok() const noexcept { return status == FitStatus::ok; }
  std::size_t dof() const noexcept { return points > parameters ? points - parameters : 0; }
};

// y ≈ Σ cᵢ·xⁱ for i = 0 (or 1 without intercept) .. order.
FitResult fit_polynomial(std::span<const double> x, std::span<const double> y, int order,
                         const FitOptions& options = {});

// y ≈ c0 + Σ cⱼ·xⱼ (several regressors, each one column).
FitResult fit_linear(const std::vector<std::span<const double>>& xs, std::span<const double> y,
                     const FitOptions& options = {});

// y ≈ Σⱼ aⱼ·columns[j] for a design the caller built (columns[j][i]: column
// j at point i; e.g. powers of a centred variable beside other regressors).
// Each column is divided by a power of two ≥ its largest |value| (exact),
// then solved as above (steps 2–5, intercept-free: the design holds its own
// constant column if it has one). to_plain (p × p, row-major; empty: the
// identity) maps the solution to the reported coefficients b = to_plain·a,
// e.g. powers of u = (x − c)/h to powers of x; std_errors and covariance are
// those of b. R² is about the mean of y.
FitResult fit_design(const std::vector<std::vector<double>>& columns, std::span<const double> y,
                     std::span<const double> to_plain = {}, const FitOptions& options = {});

// Σ cᵢ·xⁱ by Horner's rule, ascending coefficients.
double evaluate_polynomial(std::span<const double> coefficients, double x) noexcept;

}  // namespace resotherm::fit
