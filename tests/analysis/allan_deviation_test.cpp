// The Allan family held to an independent, direct implementation from the
// averages of y (no running sums, no FFT), on random data, to 1e-9 relative;
// exactness under a large mean; the FFT path for many τ against direct sums.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/total_deviation.hpp"
#include "resotherm/error.hpp"
#include "analysis/support/white_and_walk.hpp"

namespace resotherm::analysis {
namespace {

// White FM plus a random walk, so several slopes are exercised.
std::vector<double> noisy_record(std::size_t n, unsigned seed, double mean = 0.0) {
  return test::white_and_walk(n, seed, mean);
}

// ȳ over y[i .. i+m).
double average(const std::vector<double>& y, std::size_t i, std::size_t m) {
  double s = 0;
  for (std::size_t k = i; k < i + m; ++k) s += y[k];
  return s / static_cast<double>(m);
}

// SP 1065 in frequency form, straight from the definitions.
double reference(Statistic stat, const std::vector<double>& y, std::size_t m) {
  const std::size_t n = y.size();
  double sum = 0;
  std::size_t terms = 0;
  switch (stat) {
    case Statistic::adev:  // eq. (6): consecutive, non-overlapping averages
      for (std::size_t i = 0; i + 2 * m <= n; i += m, ++terms) {
        const double d = average(y, i + m, m) - average(y, i, m);
        sum += d * d;
      }
      return std::sqrt(sum / (2.0 * static_cast<double>(terms)));
    case Statistic::oadev:  // eq. (10)
      for (std::size_t i = 0; i + 2 * m <= n; ++i, ++terms) {
        const double d = average(y, i + m, m) - average(y, i, m);
        sum += d * d;
      }
      return std::sqrt(sum / (2.0 * static_cast<double>(terms)));
    case Statistic::hdev:  // eq. (17): consecutive, non-overlapping averages
      for (std::size_t i = 0; i + 3 * m <= n; i += m, ++terms) {
        const double d = average(y, i + 2 * m, m) - 2 * average(y, i + m, m) + average(y, i, m);
        sum += d * d;
      }
      return std::sqrt(sum / (6.0 * static_cast<double>(terms)));
    case Statistic::ohdev:  // eq. (18)
      for (std::size_t i = 0; i + 3 * m <= n; ++i, ++terms) {
        const double d = average(y, i + 2 * m, m) - 2 * average(y, i + m, m) + average(y, i, m);
        sum += d * d;
      }
      return std::sqrt(sum / (6.0 * static_cast<double>(terms)));
    case Statistic::mdev:
    case Statistic::tdev: {  // eq. (14): averages of m consecutive overlapping differences
      for (std::size_t j = 0; j + 3 * m <= n + 1; ++j, ++terms) {
        double inner = 0;
        for (std::size_t i = j; i < j + m; ++i) inner += average(y, i + m, m) - average(y, i, m);
        inner /= static_cast<double>(m);
        sum += inner * inner;
      }
      const double mdev = std::sqrt(sum / (2.0 * static_cast<double>(terms)));
      return stat == Statistic::mdev ? mdev : mdev * static_cast<double>(m) / std::sqrt(3.0);
    }
    default: break;  // the others: hadamard_parabolic_tie_test.cpp, total_deviation_test.cpp
  }
  return NAN;
}

constexpr Statistic all_stats[] = {Statistic::adev, Statistic::oadev, Statistic::mdev, Statistic::hdev,
                                   Statistic::tdev, Statistic::ohdev};

TEST(AllanDeviation, EveryStatisticMatchesADirectImplementationOnRandomData) {
  const auto y = noisy_record(1500, 7);
  const std::vector<std::size_t> m = {1, 2, 3, 5, 8, 16, 33, 64, 100, 250, 370};
  for (Statistic stat : all_stats) {
    SCOPED_TRACE(std::string(name(stat)));
    const auto r = deviation(stat, centred_phase(y, 1.0), m);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double want = reference(stat, y, m[i]);
      EXPECT_NEAR(r.deviation[i], want, 1e-9 * want) << "m = " << m[i];
      EXPECT_EQ(r.n_terms[i], n_terms(stat, y.size(), m[i]));
    }
  }
}

TEST(AllanDeviation, TauIsMTimesTau0AndTdevCarriesSeconds) {
  const auto y = noisy_record(400, 3);
  const std::vector<std::size_t> m = {1, 4, 20};
  const auto md = deviation(Statistic::mdev, centred_phase(y, 0.01), m);
  const auto td = deviation(Statistic::tdev, centred_phase(y, 0.01), m);
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_DOUBLE_EQ(md.tau_s[i], 0.01 * static_cast<double>(m[i]));
    // eq. (15): TDEV = τ/√3 · MDEV
    EXPECT_NEAR(td.deviation[i], md.tau_s[i] / std::sqrt(3.0) * md.deviation[i], 1e-12 * td.deviation[i]);
  }
  // τ0 does not change the fractional-frequency deviations.
  const auto a1 = deviation(Statistic::oadev, centred_phase(y, 1.0), m);
  const auto a2 = deviation(Statistic::oadev, centred_phase(y, 0.01), m);
  for (std::size_t i = 0; i < m.size(); ++i) EXPECT_NEAR(a1.deviation[i], a2.deviation[i], 1e-14 * a1.deviation[i]);
}

TEST(AllanDeviation, WhiteNoiseFallsWithTheMinusHalfSlope) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 2.0);
  std::vector<double> y(1 << 18);
  for (auto& v : y) v = g(rng);
  const auto r = deviation(Statistic::oadev, centred_phase(y, 1.0), std::vector<std::size_t>{1, 64});
  EXPECT_NEAR(r.deviation[0], 2.0, 0.02);
  // σ(64)/σ(1) = 64^(-1/2) = 1/8 for white FM; ~3 % statistical spread at m = 64.
  EXPECT_NEAR(r.deviation[1] / r.deviation[0], 0.125, 0.125 * 0.06);
}

// A large mean must not cost digits: the same noise with and without a mean
// 10^6 times the noise, and (the 100×) on 10^6 samples.
void expect_mean_free(std::size_t n, double mean, unsigned seed) {
  const auto noise = noisy_record(n, seed);
  std::vector<double> shifted(noise);
  for (auto& v : shifted) v += mean;
  // The shifted record is what a file would hold; undo the shift on the
  // rounded values themselves, so both hold the same numbers (the
  // subtraction is exact where a value is within a factor 2 of the mean,
  // Sterbenz, and within half an ulp of the noise otherwise).
  std::vector<double> unshifted(shifted);
  for (auto& v : unshifted) v -= mean;
  const auto a = centred_phase(shifted, 1.0);
  const auto b = centred_phase(unshifted, 1.0);
  for (Statistic stat : all_stats) {
    SCOPED_TRACE(std::string(name(stat)));
    std::vector<std::size_t> m;
    for (std::size_t v = 1; v <= grid_limit(stat, n); v *= 4) m.push_back(v);
    const auto ra = deviation(stat, a, m);
    const auto rb = deviation(stat, b, m);
    for (std::size_t i = 0; i < m.size(); ++i)
      EXPECT_NEAR(ra.deviation[i], rb.deviation[i], 1e-9 * rb.deviation[i]) << "m = " << m[i];
  }
}

TEST(AllanDeviation, AMeanAMillionTimesTheNoiseCostsNoDigits) { expect_mean_free(100000, 1e6, 5); }
TEST(AllanDeviation, AMeanAHundredTimesTheNoiseOnAMillionSamplesCostsNoDigits) {
  expect_mean_free(1000000, 100.0, 6);
}

// The FFT lag-product path (every m at once) against the direct sums.
TEST(AllanDeviation, AllTauFftPathMatchesTheDirectSums) {
  for (unsigned seed : {1u, 2u}) {
    const auto y = noisy_record(seed == 1 ? 3001 : 2048, seed, 50.0);
    const auto phase = centred_phase(y, 1.0);
    DeviationOptions fft;
    fft.fast_above_count = 0;
    fft.fft_from_m = 1;
    DeviationOptions direct;
    direct.fast_above_count = 1u << 30;
    for (Statistic stat : {Statistic::oadev, Statistic::ohdev}) {
      SCOPED_TRACE(std::string(name(stat)) + " seed " + std::to_string(seed));
      std::vector<std::size_t> m(max_averaging_factor(stat, y.size()));
      for (std::size_t i = 0; i < m.size(); ++i) m[i] = i + 1;
      const auto a = deviation(stat, phase, m, fft);
      const auto b = deviation(stat, phase, m, direct);
      double worst = 0;
      for (std::size_t i = 0; i < m.size(); ++i)
        worst = std::max(worst, std::abs(a.deviation[i] / b.deviation[i] - 1));
      EXPECT_LT(worst, 1e-9);
    }
  }
}

// Phase x_k = τ0·Σ_{i<k} y_i (SP 1065 eq. (5)), summed in long double.
std::vector<double> phase_of_rates(const std::vector<double>& y, double tau0_s, double x0 = 0.0) {
  std::vector<double> x(y.size() + 1);
  long double acc = x0;
  x[0] = x0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    acc += static_cast<long double>(y[i]) * tau0_s;
    x[i + 1] = static_cast<double>(acc);
  }
  return x;
}

TEST(AllanDeviation, PhaseDataGiveTheDeviationsOfTheirRates) {
  const auto y = noisy_record(1500, 9, 3.0);
  const auto x = phase_of_rates(y, 0.1, 40.0);
  const std::vector<std::size_t> m = {1, 2, 3, 4, 8, 16, 33, 64, 100, 250, 370};
  for (Statistic stat : {Statistic::adev, Statistic::oadev, Statistic::hdev, Statistic::ohdev, Statistic::mdev,
                         Statistic::tdev, Statistic::gradev, Statistic::totdev, Statistic::pdev}) {
    SCOPED_TRACE(std::string(name(stat)));
    const auto want = deviation(stat, centred_phase(y, 0.1), m);
    const auto got = phase_deviation(stat, x, 0.1, m);
    EXPECT_EQ(got.statistic, stat);
    EXPECT_EQ(got.n_terms, want.n_terms);
    EXPECT_EQ(got.tau_s, want.tau_s);
    for (std::size_t i = 0; i < m.size(); ++i)
      EXPECT_NEAR(got.deviation[i], want.deviation[i], 1e-9 * want.deviation[i]) << "m = " << m[i];
  }
  EXPECT_THROW(phase_deviation(Statistic::oadev, std::vector<double>{1.0}, 1.0, std::vector<std::size_t>{1}),
               resotherm::DataError);
  EXPECT_THROW(phase_deviation(Statistic::oadev, x, 0.0, std::vector<std::size_t>{1}), resotherm::DataError);
  EXPECT_THROW(phase_deviation(Statistic::oadev, x, 0.1, std::vector<std::size_t>{751}), resotherm::DataError);
}

// A clock's phase runs off with its frequency offset: 10^6 times the noise
// per step here. Second differences of x itself keep the digits a centred
// running sum (which rounds x_k − x_0, the whole ramp) loses: held to long
// double differences of the same doubles.
TEST(AllanDeviation, PhaseWithALargeFrequencyOffsetKeepsItsDigits) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 1e-9);
  std::vector<double> x(200001);
  double walk = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    walk += g(rng);
    x[k] = 5.0 + 1e-3 * static_cast<double>(k) + walk;
  }
  const std::vector<std::size_t> m = {1, 4, 64, 1024, 16384};
  for (Statistic stat : {Statistic::oadev, Statistic::ohdev}) {
    SCOPED_TRACE(std::string(name(stat)));
    const auto r = phase_deviation(stat, x, 1.0, m);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const std::size_t v = m[i], terms = r.n_terms[i];
      long double sum = 0;
      for (std::size_t j = 0; j < terms; ++j) {
        const long double d =
            stat == Statistic::oadev
                ? static_cast<long double>(x[j + 2 * v]) - 2.0L * x[j + v] + x[j]
                : static_cast<long double>(x[j + 3 * v]) - 3.0L * x[j + 2 * v] + 3.0L * x[j + v] - x[j];
        sum += d * d;
      }
      const long double k = stat == Statistic::oadev ? 2.0L : 6.0L;
      const double want = static_cast<double>(std::sqrt(sum / (k * terms)) / v);
      EXPECT_NEAR(r.deviation[i], want, 1e-9 * want) << "m = " << v;
    }
  }
}

// The sums at a τ are the same bits whichever other τ are asked with it (the
// AVX-512 kernels sum doubling chains of factors together) and on any
// number of threads.
TEST(AllanDeviation, AFactorsSigmaIsTheSameBitsAloneInAGridAndOnAnyThreads) {
  const auto y = noisy_record(70000, 12, 1.0);
  const auto phase = centred_phase(y, 1.0);
  const auto x = phase_of_rates(y, 1.0);
  std::vector<std::size_t> octave;
  for (std::size_t v = 1; v <= 8192; v *= 2) octave.push_back(v);
  const std::vector<std::size_t> decade = {1, 2, 4, 10, 20, 40, 100, 200, 400, 1000, 2000, 4000};
  const std::vector<std::size_t>* grids[] = {&octave, &decade};
  for (Statistic stat : {Statistic::oadev, Statistic::ohdev, Statistic::mdev, Statistic::tdev, Statistic::totdev}) {
    for (const std::vector<std::size_t>* grid : grids) {
      SCOPED_TRACE(std::string(name(stat)) + (grid == &octave ? " octave" : " decade"));
      const auto all = deviation(stat, phase, *grid);
      const auto threaded = deviation(stat, phase, *grid, {.threads = 3});
      const auto of_x = phase_deviation(stat, x, 1.0, *grid);
      const auto of_x_threaded = phase_deviation(stat, x, 1.0, *grid, {.threads = 3});
      for (std::size_t i = 0; i < grid->size(); ++i) {
        const std::size_t one[] = {(*grid)[i]};
        EXPECT_EQ(all.deviation[i], deviation(stat, phase, one).deviation[0]) << "m = " << one[0];
        EXPECT_EQ(all.deviation[i], threaded.deviation[i]) << "m = " << one[0];
        EXPECT_EQ(of_x.deviation[i], phase_deviation(stat, x, 1.0, one).deviation[0]) << "m = " << one[0];
        EXPECT_EQ(of_x.deviation[i], of_x_threaded.deviation[i]) << "m = " << one[0];
      }
    }
  }
}

TEST(AllanDeviation, RefusesFactorsWithoutTerms) {
  const auto y = noisy_record(10, 1);
  const auto p = centred_phase(y, 1.0);
  EXPECT_NO_THROW(deviation(Statistic::oadev, p, std::vector<std::size_t>{5}));
  EXPECT_THROW(deviation(Statistic::oadev, p, std::vector<std::size_t>{6}), resotherm::DataError);
  EXPECT_THROW(deviation(Statistic::hdev, p, std::vector<std::size_t>{4}), resotherm::DataError);
  EXPECT_THROW(deviation(Statistic::ohdev, p, std::vector<std::size_t>{4}), resotherm::DataError);
  EXPECT_NO_THROW(deviation(Statistic::hdev, p, std::vector<std::size_t>{3}));  // ⌊10/3⌋ − 2 = 1 term
  EXPECT_THROW(deviation(Statistic::oadev, p, std::vector<std::size_t>{0}), resotherm::DataError);
  EXPECT_THROW(centred_phase(y, 0.0), resotherm::DataError);
}

}  // namespace
}  // namespace resotherm::analysis
