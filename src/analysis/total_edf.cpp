#include "resotherm/analysis/total_edf.hpp"

#include <algorithm>
#include <cmath>

#include "resotherm/analysis/confidence.hpp"
#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

// SP 1065 Table 5 with α clamped to its range, and m below n_phase/2 as it needs.
double table5(int alpha, std::size_t m, std::size_t n_samples) {
  const std::size_t n_phase = n_samples + 1;
  return simple_edf(std::clamp(alpha, -2, 2), std::min(m, (n_phase - 1) / 2), n_phase);
}

// Thêo1 (Howe and Peppler 2003; SP 1065 §5.2.15): r = 0.75·m, N phase points.
double theo1_edf(int alpha, std::size_t m, std::size_t n_samples) {
  const double n = static_cast<double>(n_samples + 1), r = 0.75 * static_cast<double>(m);
  switch (std::clamp(alpha, -2, 2)) {
    case 2: return 0.86 * (n + 1) * (n - 4 * r / 3) / (n - r) * (r / (r + 1.14));
    case 1: return (4.798 * n * n - 6.374 * n * r + 12.387 * r) / (std::sqrt(r + 36.6) * (n - r)) * (r / (r + 0.3));
    case 0: {
      const double r32 = r * std::sqrt(r);
      return ((4.1 * n + 0.8) / r - (3.1 * n + 6.5) / n) * (r32 / (r32 + 5.2));
    }
    case -1: return (2 * n * n - 1.3 * n * r - 3.5 * r) / (n * r) * (r * r * r / (r * r * r + 2.3));
    default: {
      const double a = 4.4 * n - 1;
      return (4.4 * n - 2) / (2.9 * r) * ((a * a - 8.6 * r * a + 11.4 * r * r) / ((4.4 * n - 3) * (4.4 * n - 3)));
    }
  }
}

}  // namespace

double total_edf(Statistic stat, int alpha, std::size_t m, std::size_t n_samples) {
  // T/τ with T = N_phase·τ0 (Stable32's: its PHASE.DAT totdev intervals fit 1001/m, not 1000/m).
  const double t_over_tau = static_cast<double>(n_samples + 1) / static_cast<double>(m);
  switch (stat) {
    case Statistic::totdev: {
      if (alpha > 0) return table5(alpha, m, n_samples);
      static constexpr double b[] = {1.50, 1.17, 0.93}, c[] = {0.0, 0.22, 0.36};
      const int k = std::min(-alpha, 2);
      return b[k] * t_over_tau - c[k];
    }
    case Statistic::mtotdev:
    case Statistic::ttotdev: {
      const int a = std::clamp(alpha, -2, 2);
      if (m < 10) return equivalent_dof(VarianceKind{2, true, true}, a, m, n_samples + 1);
      static constexpr double b[] = {1.90, 1.20, 1.10, 0.85, 0.75}, c[] = {2.10, 1.40, 1.20, 0.50, 0.31};
      return b[2 - a] * t_over_tau - c[2 - a];
    }
    case Statistic::htotdev: {
      if (m < 10 || alpha > 0 || alpha < -2) return table5(alpha, m, n_samples);
      static constexpr double b0[] = {0.546, 0.667, 0.909}, b1[] = {1.41, 2.00, 1.00};
      return t_over_tau / (b0[-alpha] + b1[-alpha] / t_over_tau);
    }
    case Statistic::theo1: return theo1_edf(alpha, m, n_samples);
    default: throw RequestError("total_edf: not a total or Theo1 statistic");
  }
}

}  // namespace resotherm::analysis
