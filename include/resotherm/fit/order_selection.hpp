#pragma once
// Choosing a polynomial order from the data (docs/physics.md: real gyros need
// orders 1–4; the seed paper's 2 is one case).
//
// Criterion: nested-model F-tests (the extra-sum-of-squares test, e.g.
// Draper & Smith, Applied Regression Analysis, §6; NIST/SEMATECH
// e-Handbook 4.4.4). An order m is accepted when no higher order h fits
// significantly better:
//   F = ((RSS_m − RSS_h)/(p_h − p_m)) / (RSS_h/(n − p_h)),
//   p-value = P(F(p_h − p_m, n − p_h) > F) ≥ alpha for every scored h > m,
// and the chosen order is the lowest accepted one. Why not a score such as
// PRESS or AIC(c): with 5–10 plateau means those pick a too-high order in
// 15–25 % of draws even with a one-standard-error rule (measured, see
// docs/fit.md), because the comparison is scale-free: small noise does not
// help. The F-test bounds that rate by alpha per comparison, needs only one
// residual degree of freedom at the highest order, and still never
// under-fits when the noise is small against the top term.
// Every scored order also reports its exact leave-one-out mean squared
// prediction error (PRESS/n, from the leverages: e_i/(1 − h_ii)).
#include <span>
#include <string>
#include <vector>

#include "resotherm/fit/least_squares.hpp"

namespace resotherm::fit {

struct OrderSelectionOptions {
  int min_order = 1;
  // Capped further by the data: an order is scored only when it leaves one
  // residual degree of freedom (order ≤ n − 2), the x hold order + 1
  // distinct values and the fit is not rank deficient.
  int max_order = 4;
  // Significance level of each F-test: a higher order must fit better with
  // p-value < alpha to be preferred (chance of preferring it when the lower
  // order is true: about alpha per comparison).
  double alpha = 0.01;
};

struct OrderScore {
  int order = 0;
  double score = 0.0;       // leave-one-out mean squared prediction error PRESS/n (units of y²); lower is better
  double residual_sd = 0.0; // of the fit at this order
  double p_value = 1.0;     // smallest F-test p-value of a higher order against this one (1 if none)
};

struct OrderSelection {
  int order = 0;                  // chosen; 0 when no order could be scored
  std::string criterion;          // human-readable name of the criterion used
  std::vector<OrderScore> scores; // every order scored, ascending
  FitResult fit;                  // the fit at the chosen order (status/message say why not, if none)
  bool ok() const noexcept { return fit.ok(); }
};

OrderSelection select_polynomial_order(std::span<const double> x, std::span<const double> y,
                                       const OrderSelectionOptions& options = {});

}  // namespace resotherm::fit
