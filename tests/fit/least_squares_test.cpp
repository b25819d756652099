// Least squares on cases with answers worked out by hand, exact polynomials,
// and the ways a fit must refuse (rank deficiency, too few points, bad input).
#include "resotherm/fit/least_squares.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace {

using resotherm::fit::evaluate_polynomial;
using resotherm::fit::fit_linear;
using resotherm::fit::fit_polynomial;
using resotherm::fit::FitOptions;
using resotherm::fit::FitStatus;

// Relative tolerance for results that are exact in real arithmetic: a few
// hundred ulps covers the QR's rounding on these well-conditioned problems.
constexpr double exact_rel = 1e-13;

void expect_close(double actual, double expected, double rel = exact_rel) {
  EXPECT_NEAR(actual, expected, rel * std::max(1.0, std::fabs(expected))) << "expected " << expected;
}

// x = 1..4, y = 1,3,2,4. By hand: x̄ = ȳ = 2.5, Sxx = 5, Sxy = 4, slope 0.8,
// intercept 0.5, residuals −0.3, 0.9, −0.9, 0.3, RSS = 1.8, s² = 0.9,
// se(slope) = √(s²/Sxx) = √0.18, se(intercept) = √(s²(1/n + x̄²/Sxx)) = √1.35,
// TSS = 5, R² = 0.64, leverages 1/n + (x − x̄)²/Sxx = 0.7, 0.3, 0.3, 0.7.
TEST(FitPolynomial, StraightLineMatchesTheHandCalculation) {
  const std::vector<double> x{1, 2, 3, 4}, y{1, 3, 2, 4};
  const auto r = fit_polynomial(x, y, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.message.empty());
  expect_close(r.coefficients[0], 0.5);
  expect_close(r.coefficients[1], 0.8);
  expect_close(r.std_errors[0], std::sqrt(1.35));
  expect_close(r.std_errors[1], std::sqrt(0.18));
  expect_close(r.residual_sd, std::sqrt(0.9));
  expect_close(r.r_squared, 0.64);
  const std::vector<double> residuals{-0.3, 0.9, -0.9, 0.3}, leverages{0.7, 0.3, 0.3, 0.7};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.residuals[i], residuals[i], 1e-14);
    EXPECT_NEAR(r.leverages[i], leverages[i], 1e-14);
  }
  EXPECT_EQ(r.points, 4u);
  EXPECT_EQ(r.parameters, 2u);
  EXPECT_EQ(r.rank, 2u);
  EXPECT_EQ(r.dof(), 2u);
}

// y = B1·x through the origin, x = 1,2,3, y = 1,3,2: B1 = Σxy/Σx² = 13/14,
// RSS = Σy² − B1·Σxy = 27/14, R² = 1 − RSS/Σy² = 169/196 (NIST's NoInt
// definition), se(B1) = √(RSS/(n−1)/Σx²) = √(27/392).
TEST(FitPolynomial, NoInterceptUsesTheUncentredRSquared) {
  const std::vector<double> x{1, 2, 3}, y{1, 3, 2};
  const auto r = fit_polynomial(x, y, 1, {.intercept = false});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.coefficients.size(), 1u);
  expect_close(r.coefficients[0], 13.0 / 14.0);
  expect_close(r.r_squared, 169.0 / 196.0);
  expect_close(r.std_errors[0], std::sqrt(27.0 / 392.0));
  expect_close(r.residual_sd, std::sqrt(27.0 / 28.0));
}

// An exact cubic on points far from the origin (x = 1000..1019, as a
// frequency in Hz would be). Plain powers are badly conditioned there: one
// ulp of error in the y data alone would move c0..c3 by about 4.6e-2,
// 1.4e-4, 1.4e-7, 4.5e-11 (rms, from the pseudo-inverse). The data here are
// exact, so we ask for 1/100 of that: centring plus the long-double
// refinement must do better than the data's own rounding.
TEST(FitPolynomial, RecoversAnExactPolynomialFarFromTheOrigin) {
  const std::vector<double> c{3.0, -2.0, 0.5, 0.25};
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) {
    x.push_back(1000.0 + i);
    y.push_back(evaluate_polynomial(c, 1000.0 + i));  // exact: multiples of 1/4 below 2^53
  }
  const auto r = fit_polynomial(x, y, 3);
  ASSERT_TRUE(r.ok()) << r.message;
  const double tolerance[] = {4.6e-4, 1.4e-6, 1.4e-9, 4.5e-13};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(r.coefficients[k], c[k], tolerance[k]) << "c" << k;
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(evaluate_polynomial(r.coefficients, x[i]), y[i], 1e-13 * y[i]);
  EXPECT_LT(r.residual_sd, 1e-15 * y.back());
  EXPECT_DOUBLE_EQ(r.r_squared, 1.0);
}

TEST(FitPolynomial, ExactQuadraticInNegativeXAndOrderZero) {
  std::vector<double> x, y;
  for (int i = 0; i < 9; ++i) {
    x.push_back(-4.0 + 0.5 * i);
    y.push_back(1.5 - 0.25 * x.back() + 2.0 * x.back() * x.back());
  }
  const auto q = fit_polynomial(x, y, 2);
  ASSERT_TRUE(q.ok());
  expect_close(q.coefficients[0], 1.5);
  expect_close(q.coefficients[1], -0.25);
  expect_close(q.coefficients[2], 2.0);
  // Order 0: the mean, its standard error s/√n.
  const auto m = fit_polynomial(x, y, 0);
  ASSERT_TRUE(m.ok());
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / 9.0;
  expect_close(m.coefficients[0], mean);
  expect_close(m.std_errors[0], m.residual_sd / 3.0);
  EXPECT_NEAR(m.r_squared, 0.0, 1e-15);
}

TEST(FitPolynomial, LeveragesSumToTheNumberOfCoefficients) {
  std::vector<double> x, y;
  for (int i = 0; i < 15; ++i) {
    x.push_back(std::sqrt(i + 1.0));
    y.push_back(std::sin(i));
  }
  const auto r = fit_polynomial(x, y, 3);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(std::accumulate(r.leverages.begin(), r.leverages.end(), 0.0), 4.0, 1e-12);
  // Residuals are orthogonal to every basis column.
  for (int k = 0; k <= 3; ++k) {
    double dot = 0, scale = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      dot += r.residuals[i] * std::pow(x[i], k);
      scale += std::fabs(r.residuals[i] * std::pow(x[i], k));
    }
    EXPECT_LT(std::fabs(dot), 1e-13 * scale) << "power " << k;
  }
}

TEST(FitPolynomial, AsManyPointsAsCoefficientsInterpolatesWithUndefinedErrors) {
  const std::vector<double> x{0, 1, 2}, y{1, 0, 3};  // y = 1 − 3x + 2x²
  const auto r = fit_polynomial(x, y, 2);
  ASSERT_TRUE(r.ok()) << r.message;
  expect_close(r.coefficients[0], 1.0);
  expect_close(r.coefficients[1], -3.0);
  expect_close(r.coefficients[2], 2.0);
  EXPECT_EQ(r.dof(), 0u);
  EXPECT_TRUE(std::isnan(r.residual_sd));
  for (double se : r.std_errors) EXPECT_TRUE(std::isnan(se));
}

TEST(FitPolynomial, TooFewPointsIsReported) {
  const std::vector<double> x{0, 1}, y{1, 2};
  const auto r = fit_polynomial(x, y, 2);
  EXPECT_EQ(r.status, FitStatus::too_few_points);
  EXPECT_EQ(r.message, "2 points cannot determine 3 coefficients (order 2)");
  EXPECT_TRUE(r.coefficients.empty());
  EXPECT_EQ(fit_polynomial({}, {}, 0).status, FitStatus::too_few_points);
}

TEST(FitPolynomial, RankDeficiencyIsReportedNotHidden) {
  // Three distinct temperatures cannot carry a cubic.
  const std::vector<double> x{10, 10, 20, 20, 30, 30}, y{1, 1.1, 2, 2.1, 3.5, 3.4};
  const auto r = fit_polynomial(x, y, 3);
  EXPECT_EQ(r.status, FitStatus::rank_deficient);
  EXPECT_EQ(r.message, "rank deficient: order 3 needs 4 distinct x values, the data has 3");
  EXPECT_FALSE(r.ok());
  // A constant x cannot carry a slope.
  const std::vector<double> flat(6, 25.0);
  const auto s = fit_polynomial(flat, y, 1);
  EXPECT_EQ(s.status, FitStatus::rank_deficient);
  EXPECT_EQ(s.rank, 1u);
}

TEST(FitPolynomial, NumericalRankDeficiencyIsCaughtByTheQr) {
  // Four distinct x, but two of them 1e-14 apart: the cubic's fourth
  // direction is determined to about 1e-14 of the others, beyond the 1e-13
  // threshold. Centring cannot help: the spread is real, the gap is not.
  const std::vector<double> x{0, 0, 1, 1, 2, 2 + 1e-14}, y{1, 1.1, 2, 2.1, 3.5, 3.4};
  const auto r = fit_polynomial(x, y, 3);
  EXPECT_EQ(r.status, FitStatus::rank_deficient) << r.message;
  EXPECT_EQ(r.rank, 3u);
  EXPECT_EQ(r.dependent_columns.size(), 1u);
  EXPECT_NE(r.message.find("rank deficient: rank 3 of 4 coefficients"), std::string::npos) << r.message;
  // Spread that is real, however small, is fine after centring.
  std::vector<double> tight;
  for (int i = 0; i < 8; ++i) tight.push_back(1.0 + 1e-9 * i);
  const std::vector<double> ramp{0, 1, 2, 3, 4, 5, 6, 7};
  const auto t = fit_polynomial(tight, ramp, 1);
  ASSERT_TRUE(t.ok()) << t.message;
  EXPECT_NEAR(t.coefficients[1], 1e9, 1e9 * 1e-6);  // x itself carries 1e-7 relative rounding
}

TEST(FitPolynomial, BadInputIsRefused) {
  const std::vector<double> x{0, 1, 2}, y{1, 2};
  EXPECT_EQ(fit_polynomial(x, y, 1).status, FitStatus::bad_input);
  const std::vector<double> y_nan{1, NAN, 2};
  EXPECT_EQ(fit_polynomial(x, y_nan, 1).status, FitStatus::bad_input);
  const std::vector<double> y3{1, 2, 3};
  EXPECT_EQ(fit_polynomial(x, y3, -1).status, FitStatus::bad_input);
  EXPECT_EQ(fit_polynomial(x, y3, 0, {.intercept = false}).status, FitStatus::bad_input);
}

// y = 1 + 2·x1 − 3·x2 exactly, with x1 and x2 of very different sizes.
TEST(FitLinear, RecoversAnExactPlane) {
  std::vector<double> x1, x2, y;
  for (int i = 0; i < 12; ++i) {
    x1.push_back(1e4 + i);
    x2.push_back(0.001 * ((i * 7) % 5));
    y.push_back(1 + 2 * x1.back() - 3 * x2.back());
  }
  const auto r = fit_linear({x1, x2}, y);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.coefficients[0], 1.0, 1e-9);
  EXPECT_NEAR(r.coefficients[1], 2.0, 1e-13);
  EXPECT_NEAR(r.coefficients[2], -3.0, 1e-9);
}

TEST(FitLinear, OneRegressorAgreesWithThePolynomialLine) {
  const std::vector<double> x{1, 2, 3, 4}, y{1, 3, 2, 4};
  const auto a = fit_linear({x}, y);
  const auto b = fit_polynomial(x, y, 1);
  ASSERT_TRUE(a.ok());
  for (std::size_t k = 0; k < 2; ++k) {
    expect_close(a.coefficients[k], b.coefficients[k]);
    expect_close(a.std_errors[k], b.std_errors[k]);
  }
  const auto n = fit_linear({x}, y, {.intercept = false});
  ASSERT_TRUE(n.ok());
  expect_close(n.coefficients[0], fit_polynomial(x, y, 1, {.intercept = false}).coefficients[0]);
}

TEST(FitLinear, RoundedLinearCombinationIsRankDeficient) {
  // x3 = x1 + x2/3 in floating point: dependent up to rounding (1e-16).
  std::vector<double> x1, x2, x3, y;
  for (int i = 0; i < 10; ++i) {
    x1.push_back(std::sqrt(i + 2.0));
    x2.push_back(std::sin(i));
    x3.push_back(x1.back() + x2.back() / 3.0);
    y.push_back(std::cos(i));
  }
  const auto r = fit_linear({x1, x2, x3}, y);
  EXPECT_EQ(r.status, FitStatus::rank_deficient) << r.message;
  EXPECT_EQ(r.rank, 3u);
  EXPECT_TRUE(r.coefficients.empty());
}

TEST(FitLinear, DependentColumnsAreNamed) {
  const std::vector<double> x1{1, 2, 3, 4, 5}, x2{2, 1, 4, 3, 6}, y{1, 2, 2, 3, 5};
  std::vector<double> x3;
  for (std::size_t i = 0; i < 5; ++i) x3.push_back(x1[i] + 2 * x2[i]);
  const auto r = fit_linear({x1, x2, x3}, y);
  EXPECT_EQ(r.status, FitStatus::rank_deficient);
  EXPECT_EQ(r.rank, 3u);
  ASSERT_EQ(r.dependent_columns.size(), 1u);
  EXPECT_GE(r.dependent_columns[0], 1u);  // one of x1, x2, x3 (index 0 is the intercept)
  EXPECT_NE(r.message.find("rank 3 of 4"), std::string::npos) << r.message;
  EXPECT_EQ(fit_linear({x1, x2, x3}, std::vector<double>{1, 2, 3}).status, FitStatus::bad_input);
  EXPECT_EQ(fit_linear({x1, x2}, std::vector<double>(x1.begin(), x1.begin() + 2)).status, FitStatus::bad_input);
  const std::vector<double> a{1, 2}, b{3, 5}, c{1, 1};
  EXPECT_EQ(fit_linear({a, b}, c).status, FitStatus::too_few_points);
}

TEST(EvaluatePolynomial, HornerInAscendingOrder) {
  const std::vector<double> c{1, -2, 3};
  EXPECT_EQ(evaluate_polynomial(c, 2.0), 1 - 4 + 12);
  EXPECT_EQ(evaluate_polynomial({}, 2.0), 0.0);
}

}  // namespace

namespace {

using resotherm::fit::fit_design;

// A design the caller built (powers of u = (x − c)/h) mapped back to plain
// powers gives what fit_polynomial gives; the covariance's diagonal is the
// squared standard errors.
TEST(FitDesign, CentredPowersMappedToPlainPowersAgreeWithFitPolynomial) {
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(-10.0 + 1.5 * i);
    y.push_back(1469.5 - 36.92 * x.back() - 0.25 * x.back() * x.back() + 0.5 * std::sin(7.0 * i));
  }
  const double c = 19.25, h = 29.25;
  std::vector<std::vector<double>> design(3, std::vector<double>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = (x[i] - c) / h;
    design[0][i] = 1, design[1][i] = u, design[2][i] = u * u;
  }
  // b = T·a: x-power i of ((x − c)/h)^j, row-major.
  const std::vector<double> t = {1, -c / h, c * c / (h * h), 0, 1 / h, -2 * c / (h * h), 0, 0, 1 / (h * h)};
  const auto d = fit_design(design, y, t);
  const auto p = fit_polynomial(x, y, 2);
  ASSERT_TRUE(d.ok()) << d.message;
  ASSERT_TRUE(p.ok()) << p.message;
  for (std::size_t j = 0; j < 3; ++j) {
    expect_close(d.coefficients[j], p.coefficients[j], 1e-11);
    expect_close(d.std_errors[j], p.std_errors[j], 1e-9);
    expect_close(d.covariance[j][j], d.std_errors[j] * d.std_errors[j], 1e-12);
  }
  expect_close(d.covariance[0][1], d.covariance[1][0], 1e-12);
  EXPECT_LT(d.covariance[1][2], 0.0);  // slope and curvature of a parabola centred at 19 °C anticorrelate
  expect_close(d.residual_sd, p.residual_sd, 1e-10);
}

TEST(FitDesign, RefusesAZeroColumnAndMismatchedSizes) {
  const std::vector<double> y = {1, 2, 3, 4};
  EXPECT_EQ(fit_design({{1, 1, 1, 1}, {0, 0, 0, 0}}, y).status, FitStatus::rank_deficient);
  EXPECT_EQ(fit_design({{1, 1, 1}}, y).status, FitStatus::bad_input);
  EXPECT_EQ(fit_design({{1, 1, 1, 1}}, y, std::vector<double>{1, 0}).status, FitStatus::bad_input);
  EXPECT_EQ(fit_design({{1, 2, 3, 4}, {1, 1, 1, 1}, {0, 1, 0, 1}, {5, 1, 2, 0}, {1, 0, 0, 0}}, y).status,
            FitStatus::too_few_points);
}

}  // namespace
