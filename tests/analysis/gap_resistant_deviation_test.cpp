// gradev, the gap-resistant overlapping Allan deviation, held to direct
// implementations written from its definition (allantools' gradev: the
// overlapping second differences whose inputs are present, averaged over
// their count) in long double, with and without gaps, on phase and rates.
#include "resotherm/analysis/gap_resistant_deviation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/error.hpp"
#include "support/direct_gradev.hpp"

namespace resotherm::analysis {
namespace {

using ld = long double;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::vector<double> white_plus_walk(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<double> y(n);
  double walk = 0;
  for (auto& v : y) {
    walk += 0.05 * g(rng);
    v = 2.0 + g(rng) + walk;
  }
  return y;
}

std::vector<double> integrate(const std::vector<double>& y, double tau0) {
  std::vector<double> x(y.size() + 1, 0.0);
  ld acc = 0;
  for (std::size_t k = 0; k < y.size(); ++k) x[k + 1] = static_cast<double>(acc += static_cast<ld>(tau0) * y[k]);
  return x;
}

// Punches gaps: single values and one run of `run` values from `at`.
void punch(std::vector<double>& v, std::size_t at, std::size_t run) {
  for (std::size_t k = 7; k < v.size(); k += 97) v[k] = nan;
  for (std::size_t k = at; k < at + run && k < v.size(); ++k) v[k] = nan;
}

const std::vector<std::size_t> factors = {1, 2, 3, 5, 10, 33, 100, 250, 399, 400};

TEST(GapResistantDeviation, WithoutGapsItIsOadevTermForTerm) {
  const auto y = white_plus_walk(800, 3);
  const auto phase = centred_phase(y, 0.5);
  const auto oadev = deviation(Statistic::oadev, phase, factors);
  for (GapInput input : {GapInput::rate, GapInput::phase}) {
    const auto r = gap_resistant_deviation(input, input == GapInput::rate ? y : integrate(y, 0.5), 0.5, factors);
    EXPECT_EQ(r.statistic, Statistic::gradev);
    EXPECT_EQ(r.n_terms, oadev.n_terms);
    EXPECT_EQ(r.tau_s, oadev.tau_s);
    for (std::size_t i = 0; i < factors.size(); ++i)
      EXPECT_NEAR(r.deviation[i] / oadev.deviation[i], 1.0, 1e-11) << "m = " << factors[i];
  }
  // The library statistic on a gap-free record: oadev, labelled gradev.
  const auto lib = deviation(Statistic::gradev, phase, factors);
  EXPECT_EQ(lib.statistic, Statistic::gradev);
  EXPECT_EQ(lib.deviation, oadev.deviation);
  EXPECT_EQ(lib.n_terms, oadev.n_terms);
  EXPECT_EQ(n_terms(Statistic::gradev, 800, 10), n_terms(Statistic::oadev, 800, 10));
}

TEST(GapResistantDeviation, PhaseGapsDropOnlyTheTermsThatTouchAMissingPoint) {
  auto x = integrate(white_plus_walk(800, 5), 0.5);
  punch(x, 300, 40);
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const std::size_t one[] = {factors[i]};
    const auto r = gap_resistant_deviation(GapInput::phase, x, 0.5, one);
    const test::DirectGradev want = test::direct_phase_gradev(x, 0.5, factors[i]);
    EXPECT_EQ(r.n_terms[0], want.terms) << "m = " << factors[i];
    EXPECT_LT(std::abs(r.deviation[0] / want.sigma - 1), 1e-9) << "m = " << factors[i];
  }
}

TEST(GapResistantDeviation, RateGapsDropEveryTermWhoseSpanHoldsOne) {
  auto y = white_plus_walk(800, 9);
  punch(y, 500, 25);
  const auto r = gap_resistant_deviation(GapInput::rate, y, 2.0, factors);
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const test::DirectGradev want = test::direct_rate_gradev(y, factors[i]);
    EXPECT_EQ(r.n_terms[i], want.terms) << "m = " << factors[i];
    if (want.terms == 0) {
      EXPECT_TRUE(std::isnan(r.deviation[i])) << "m = " << factors[i];
      continue;
    }
    EXPECT_LT(std::abs(r.deviation[i] / want.sigma - 1), 1e-9) << "m = " << factors[i];
  }
  // A gap every 97 samples leaves no 2m-sample span free from m = 49 on.
  EXPECT_EQ(r.n_terms.back(), 0u);
}

TEST(GapResistantDeviation, ThreadsAndTheOtherFactorsChangeNoBit) {
  auto y = white_plus_walk(3000, 2);
  punch(y, 1000, 300);
  const std::vector<std::size_t> short_factors(factors.begin(), factors.begin() + 6);  // to 33: every one has terms
  const auto all = gap_resistant_deviation(GapInput::rate, y, 1.0, short_factors, 1);
  EXPECT_EQ(all.deviation, gap_resistant_deviation(GapInput::rate, y, 1.0, short_factors, 3).deviation);
  const std::size_t one[] = {33};
  EXPECT_EQ(gap_resistant_deviation(GapInput::rate, y, 1.0, one).deviation[0], all.deviation[5]);
}

TEST(GapResistantDeviation, RefusesFactorsWithoutTermsAndABadInterval) {
  const std::vector<double> y(10, 1.0);
  const std::size_t six[] = {6};
  EXPECT_THROW(gap_resistant_deviation(GapInput::rate, y, 1.0, six), resotherm::DataError);
  const std::size_t zero[] = {0};
  EXPECT_THROW(gap_resistant_deviation(GapInput::phase, y, 1.0, zero), resotherm::DataError);
  const std::size_t one[] = {1};
  EXPECT_THROW(gap_resistant_deviation(GapInput::phase, y, 0.0, one), resotherm::DataError);
}

TEST(GapResistantDeviation, CountsMissingValuesAndFindsTheLongestStretch) {
  const std::vector<double> v = {1, nan, 2, 3, 4, nan, nan, 5, 6, 7};
  EXPECT_EQ(count_missing(v), 3u);
  const Stretch s = longest_present_stretch(v);  // the first of the two 3-long ones
  EXPECT_EQ(s.begin, 2u);
  EXPECT_EQ(s.end, 5u);
  const std::vector<double> none = {nan, nan};
  EXPECT_EQ(longest_present_stretch(none).end, 0u);
}

}  // namespace
}  // namespace resotherm::analysis
