#pragma once
// Three-cornered hat: the stability of each of three units a, b, c from the
// three pairwise difference records ab = a − b, bc = b − c, ca = c − a
// (rates, τ0 apart, the same length), assuming the units' noises are
// uncorrelated (Riley, Handbook of Frequency Stability Analysis, NIST SP
// 1065, section "Three-Cornered Hat"; Gray & Allan 1974):
//   σ²_a = ½(σ²_ab + σ²_ca − σ²_bc),  σ²_b = ½(σ²_ab + σ²_bc − σ²_ca),
//   σ²_c = ½(σ²_bc + σ²_ca − σ²_ab)
// per τ, with σ² any variance of the Allan family (default overlapping).
// A unit much quieter than the others can get a negative estimate (the
// pairwise variances' own scatter exceeds its share): it is reported as the
// negative variance it is, and its deviation as NaN, never clamped to 0.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/tau_grid.hpp"

namespace resotherm::analysis {

// {σ²_a, σ²_b, σ²_c} from {σ²_ab, σ²_bc, σ²_ca}.
std::array<double, 3> hat_variances(double var_ab, double var_bc, double var_ca) noexcept;

struct ThreeCorneredHat {
  std::array<DeviationResult, 3> pairs;         // of ab, bc, ca
  std::vector<std::size_t> m;                   // averaging factors
  std::vector<double> tau_s;                    // s
  std::array<std::vector<double>, 3> variance;  // σ² of a, b, c per τ (the rate's unit²); may be < 0
  std::array<std::vector<double>, 3> deviation; // σ of a, b, c; NaN where the variance is negative
};

// DataError if the lengths differ, RequestError if the statistic is not of
// the Allan/Hadamard family (adev, oadev, mdev, tdev, hdev, ohdev, pdev).
ThreeCorneredHat three_cornered_hat(std::span<const double> ab, std::span<const double> bc,
                                    std::span<const double> ca, double tau0_s, const TauSpec& taus = {},
                                    Statistic stat = Statistic::oadev);

}  // namespace resotherm::analysis
