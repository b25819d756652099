// hdev, ohdev, pdev, mtie and tierms held to direct implementations written
// from their definitions on the phase x (NIST SP 1065 eqs. (17), (18),
// §5.2.16, §5.2.17; Vernotte et al. 2016 / allantools for pdev), O(N·m) in
// long double, on random white + random-walk data: 1e-9 relative, mtie exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/noise_identification.hpp"
#include "resotherm/analysis/time_interval_error.hpp"
#include "resotherm/error.hpp"
#include "analysis/support/white_and_walk.hpp"

namespace resotherm::analysis {
namespace {

using ld = long double;

// Rates: white FM plus a random walk and an offset (which mtie and tierms see).
std::vector<double> noisy_rates(std::size_t n, unsigned seed, double mean = 0.3) {
  return test::white_and_walk(n, seed, mean);
}

// x_0 = 0, x_{k+1} = x_k + τ0·y_k, in long double.
std::vector<ld> integrate(const std::vector<double>& y, double tau0) {
  std::vector<ld> x(y.size() + 1, 0.0L);
  for (std::size_t k = 0; k < y.size(); ++k) x[k + 1] = x[k] + static_cast<ld>(tau0) * y[k];
  return x;
}

// SP 1065 in phase form, straight from the definitions (N + 1 = x.size()).
double direct(Statistic stat, const std::vector<ld>& x, double tau0, std::size_t m) {
  const std::size_t np = x.size();
  const ld tau = static_cast<ld>(m) * tau0;
  ld sum = 0;
  std::size_t terms = 0;
  switch (stat) {
    case Statistic::hdev:   // eq. (17): stride m
    case Statistic::ohdev:  // eq. (18): stride 1
      for (std::size_t i = 0; i + 3 * m < np; i += stat == Statistic::hdev ? m : 1, ++terms) {
        const ld d = x[i + 3 * m] - 3 * x[i + 2 * m] + 3 * x[i + m] - x[i];
        sum += d * d;
      }
      return static_cast<double>(std::sqrt(sum / (6 * tau * tau * terms)));
    case Statistic::pdev: {
      if (m == 1) {  // allantools: the Allan deviation at m = 1
        for (std::size_t i = 0; i + 2 < np; ++i, ++terms) {
          const ld d = x[i + 2] - 2 * x[i + 1] + x[i];
          sum += d * d;
        }
        return static_cast<double>(std::sqrt(sum / (2 * tau * tau * terms)));
      }
      const std::size_t big_m = np - 2 * m;  // M = N − 2m phase points (allantools, Vernotte 2020)
      for (std::size_t i = 0; i < big_m; ++i) {
        ld inner = 0;
        for (std::size_t k = 0; k < m; ++k)
          inner += ((static_cast<ld>(m) - 1) / 2 - static_cast<ld>(k)) * (x[i + k] - x[i + m + k]);
        sum += inner * inner;
      }
      const ld mm = static_cast<ld>(m);
      return static_cast<double>(std::sqrt(72 * sum / (big_m * mm * mm * mm * mm * tau * tau)));
    }
    case Statistic::tierms:
      for (std::size_t i = 0; i + m < np; ++i, ++terms) sum += (x[i + m] - x[i]) * (x[i + m] - x[i]);
      return static_cast<double>(std::sqrt(sum / terms));
    default: return NAN;
  }
}

// The brute-force MTIE over the very doubles given: exact.
double direct_mtie(const std::vector<double>& x, std::size_t m) {
  double best = 0;
  for (std::size_t i = 0; i + m < x.size(); ++i) {
    const auto [lo, hi] = std::minmax_element(x.begin() + static_cast<long>(i), x.begin() + static_cast<long>(i + m + 1));
    best = std::max(best, *hi - *lo);
  }
  return best;
}

const std::vector<std::size_t> factors = {1, 2, 3, 4, 5, 7, 8, 16, 33, 64, 100, 250, 333, 499};

TEST(HadamardParabolicTie, HadamardAndParabolicMatchDirectImplementationsOnRandomData) {
  for (double tau0 : {1.0, 0.01}) {
    const auto y = noisy_rates(1500, 7);
    const auto x = integrate(y, tau0);
    const auto phase = centred_phase(y, tau0);
    for (Statistic stat : {Statistic::hdev, Statistic::ohdev, Statistic::pdev}) {
      SCOPED_TRACE(std::string(name(stat)) + " tau0 " + std::to_string(tau0));
      std::vector<std::size_t> m;
      for (std::size_t v : factors)
        if (v <= max_averaging_factor(stat, y.size())) m.push_back(v);
      const auto r = deviation(stat, phase, m);
      for (std::size_t i = 0; i < m.size(); ++i) {
        const double want = direct(stat, x, tau0, m[i]);
        EXPECT_NEAR(r.deviation[i], want, 1e-9 * want) << "m = " << m[i];
        EXPECT_DOUBLE_EQ(r.tau_s[i], static_cast<double>(m[i]) * tau0);
      }
    }
  }
}

TEST(HadamardParabolicTie, NTermsCountTheTermsTheDefinitionsSum) {
  const std::size_t n = 1000;
  EXPECT_EQ(n_terms(Statistic::hdev, n, 1), 998u);  // Stable32's PHASE.DAT table
  EXPECT_EQ(n_terms(Statistic::hdev, n, 3), 331u);
  EXPECT_EQ(n_terms(Statistic::ohdev, n, 1), 998u);
  EXPECT_EQ(n_terms(Statistic::pdev, n, 10), 981u);   // allantools: len(phase) − 2m
  EXPECT_EQ(n_terms(Statistic::mtie, n, 1), 1000u);   // windows of m + 1 of the 1001 points
  EXPECT_EQ(n_terms(Statistic::tierms, n, 511), 490u);
  EXPECT_EQ(max_averaging_factor(Statistic::pdev, n), 500u);
  EXPECT_EQ(max_averaging_factor(Statistic::mtie, n), 1000u);
}

TEST(HadamardParabolicTie, PdevIsMdevAtOneAndNotAtLargerM) {
  const auto y = noisy_rates(2000, 3);
  const auto phase = centred_phase(y, 1.0);
  const std::vector<std::size_t> m = {1, 8};
  const auto p = deviation(Statistic::pdev, phase, m);
  const auto md = deviation(Statistic::mdev, phase, m);
  EXPECT_NEAR(p.deviation[0], md.deviation[0], 1e-12 * md.deviation[0]);
  EXPECT_GT(std::abs(p.deviation[1] / md.deviation[1] - 1), 1e-3);
}

TEST(HadamardParabolicTie, PdevOfWhitePhaseNoiseFallsAsTauToTheMinusThreeHalves) {
  // White PM: PVAR = 3·σ_x²·... ∝ τ^-3 (Vernotte et al. Table I), like MVAR.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> xw(1 << 17);
  for (auto& v : xw) v = g(rng);
  const auto y = [&] {
    std::vector<double> r;
    for (std::size_t i = 1; i < xw.size(); ++i) r.push_back(xw[i] - xw[i - 1]);
    return r;
  }();
  const auto p = deviation(Statistic::pdev, centred_phase(y, 1.0), std::vector<std::size_t>{16, 128});
  EXPECT_NEAR(std::log(p.deviation[1] / p.deviation[0]) / std::log(8.0), -1.5, 0.05);
}

TEST(HadamardParabolicTie, TimeIntervalErrorsMatchDirectImplementationsMtieExactly) {
  const auto y = noisy_rates(1200, 11);
  const auto xl = integrate(y, 0.5);
  std::vector<double> x(xl.begin(), xl.end());
  std::vector<std::size_t> m = factors;
  m.push_back(1199);
  m.push_back(1200);
  std::reverse(m.begin(), m.end());  // unsorted input keeps its order
  const auto mt = time_interval_error(Statistic::mtie, x, 0.5, m);
  const auto tr = time_interval_error(Statistic::tierms, x, 0.5, m);
  for (std::size_t i = 0; i < m.size(); ++i) {
    SCOPED_TRACE("m = " + std::to_string(m[i]));
    EXPECT_EQ(mt.m[i], m[i]);
    EXPECT_EQ(mt.deviation[i], direct_mtie(x, m[i]));  // exact
    EXPECT_EQ(mt.n_terms[i], x.size() - m[i]);
    const double want = direct(Statistic::tierms, xl, 0.5, m[i]);
    EXPECT_NEAR(tr.deviation[i], want, 1e-9 * want);
    EXPECT_DOUBLE_EQ(tr.tau_s[i], 0.5 * static_cast<double>(m[i]));
  }
  // From the centred rates, through the reconstructed phase: the same.
  const auto phase = centred_phase(y, 0.5);
  const auto xr = phase_of(phase);
  const auto mr = deviation(Statistic::mtie, phase, m);
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(mr.deviation[i], direct_mtie(xr, m[i]));
    EXPECT_NEAR(mr.deviation[i], mt.deviation[i], 1e-12 * mt.deviation[i]);
  }
}

TEST(HadamardParabolicTie, MtieOfAStepIsTheStepAndTiermsSeesTheOffset) {
  std::vector<double> x(100, 0.0);
  for (std::size_t i = 60; i < x.size(); ++i) x[i] = 2.5;
  const auto r = time_interval_error(Statistic::mtie, x, 1.0, std::vector<std::size_t>{1, 10, 99});
  for (double v : r.deviation) EXPECT_EQ(v, 2.5);
  std::vector<double> ramp(50);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 0.1 * static_cast<double>(i);  // constant rate 0.1
  const auto t = time_interval_error(Statistic::tierms, ramp, 1.0, std::vector<std::size_t>{1, 10});
  EXPECT_NEAR(t.deviation[0], 0.1, 1e-12);
  EXPECT_NEAR(t.deviation[1], 1.0, 1e-12);
}

TEST(HadamardParabolicTie, TimeIntervalErrorRefusesBadInput) {
  const std::vector<double> x = {0, 1, 3};
  EXPECT_THROW(time_interval_error(Statistic::mtie, x, 1.0, std::vector<std::size_t>{3}), resotherm::DataError);
  EXPECT_THROW(time_interval_error(Statistic::mtie, x, 1.0, std::vector<std::size_t>{0}), resotherm::DataError);
  EXPECT_THROW(time_interval_error(Statistic::oadev, x, 1.0, std::vector<std::size_t>{1}), resotherm::RequestError);
  EXPECT_NO_THROW(time_interval_error(Statistic::tierms, x, 1.0, std::vector<std::size_t>{2}));
}

// tierms at every m: the FFT path (many factors) against the direct sums,
// on a record with a frequency offset (the line is taken out and put back).
TEST(HadamardParabolicTie, TiermsFftPathMatchesTheDirectSumsAtEveryM) {
  for (unsigned seed : {1u, 2u}) {
    const auto y = noisy_rates(seed == 1 ? 3001 : 4096, seed, seed == 1 ? 50.0 : -0.2);
    const auto xl = integrate(y, 1.0);
    const std::vector<double> x(xl.begin(), xl.end());
    std::vector<std::size_t> m(y.size());
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = i + 1;
    const auto fast = time_interval_error(Statistic::tierms, x, 1.0, m, {.fast_above_count = 0, .fft_from_m = 1});
    const auto slow = time_interval_error(Statistic::tierms, x, 1.0, m, {.fast_above_count = 1u << 30});
    double worst = 0;
    for (std::size_t i = 0; i < m.size(); ++i) worst = std::max(worst, std::abs(fast.deviation[i] / slow.deviation[i] - 1));
    EXPECT_LT(worst, 1e-10) << "seed " << seed;
    for (std::size_t i = 0; i < m.size(); i += 97) {
      const double want = direct(Statistic::tierms, xl, 1.0, m[i]);
      EXPECT_NEAR(fast.deviation[i], want, 1e-9 * want);
    }
  }
}

// edf and noise identification treat ohdev as hdev was treated (GR's
// overlapping d = 3 kind, d_max 2), hdev as the non-overlapping kind, and
// give pdev, mtie, tierms no made-up interval.
TEST(HadamardParabolicTie, EdfAndNoiseIdKindsFollowTheNewNames) {
  EXPECT_EQ(variance_kind(Statistic::ohdev).d, 3);
  EXPECT_TRUE(variance_kind(Statistic::ohdev).overlapping);
  EXPECT_EQ(variance_kind(Statistic::hdev).d, 3);
  EXPECT_FALSE(variance_kind(Statistic::hdev).overlapping);
  EXPECT_EQ(noise_id_options(Statistic::hdev).d_max, 2);
  EXPECT_EQ(noise_id_options(Statistic::ohdev).d_max, 2);
  EXPECT_EQ(noise_id_options(Statistic::pdev).d_max, 1);
  const auto y = noisy_rates(500, 1);
  for (Statistic stat : {Statistic::pdev, Statistic::mtie, Statistic::tierms}) {
    const auto r = deviation(stat, centred_phase(y, 1.0), std::vector<std::size_t>{1, 4});
    const std::vector<int> alpha = {0, 0};
    const auto ci = confidence_intervals(r, alpha, y.size());
    EXPECT_TRUE(std::isnan(ci.edf[0]) && std::isnan(ci.ci_low[1]) && std::isnan(ci.ci_high[1])) << name(stat);
  }
  // ohdev's intervals are those hdev had: GR's overlapping kind.
  const auto o = deviation(Statistic::ohdev, centred_phase(y, 1.0), std::vector<std::size_t>{4});
  EXPECT_DOUBLE_EQ(confidence_intervals(o, std::vector<int>{0}, y.size()).edf[0],
                   equivalent_dof(VarianceKind{3, true, false}, 0, 4, y.size() + 1));
}

// Every m, the τ of one level spread over two threads: still the exact MTIE.
TEST(HadamardParabolicTie, MtieOfEveryFactorOverTwoThreadsIsExact) {
  const auto y = noisy_rates(600, 5);
  const auto xl = integrate(y, 1.0);
  const std::vector<double> x(xl.begin(), xl.end());
  std::vector<std::size_t> m(600);
  std::iota(m.begin(), m.end(), std::size_t{1});
  const auto r = time_interval_error(Statistic::mtie, x, 1.0, m, {.threads = 2});
  for (std::size_t i = 0; i < m.size(); ++i) ASSERT_EQ(r.deviation[i], direct_mtie(x, m[i])) << "m = " << m[i];
}

// On 10^5 samples, a τ past the thread split and m large: the parallel
// ranges of mtie and pdev give what one range gives.
TEST(HadamardParabolicTie, ThreadedRangesAgreeWithOneThread) {
  const auto y = noisy_rates(300000, 2);
  const auto phase = centred_phase(y, 1.0);
  const auto x = phase_of(phase);
  const std::vector<std::size_t> m = {1, 3, 1000, 65535, 150000};
  const auto a = time_interval_error(Statistic::mtie, x, 1.0, m, {.threads = 1});
  const auto b = time_interval_error(Statistic::mtie, x, 1.0, m, {.threads = 2});
  for (std::size_t i = 0; i < m.size(); ++i) EXPECT_EQ(a.deviation[i], b.deviation[i]);
  DeviationOptions one;
  one.threads = 1;
  DeviationOptions two;
  two.threads = 2;
  const std::vector<std::size_t> mp = {2, 77, 4096};
  const auto p1 = deviation(Statistic::pdev, phase, mp, one);
  const auto p2 = deviation(Statistic::pdev, phase, mp, two);
  for (std::size_t i = 0; i < mp.size(); ++i) EXPECT_NEAR(p1.deviation[i], p2.deviation[i], 1e-12 * p1.deviation[i]);
}

}  // namespace
}  // namespace resotherm::analysis
