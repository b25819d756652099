// The centred running sums (centred_phase.hpp) against a long-double
// reference, on records short enough for one thread and long enough for the
// threaded parts, with and without a large mean.
#include "resotherm/analysis/centred_phase.hpp"
#include "resotherm/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/support/power_law_noise.hpp"

namespace ra = resotherm::analysis;
namespace rt = resotherm::test;

namespace {

// White FM (σ = 1) plus a random walk (steps 0.05), offset by `mean`.
std::vector<double> record(std::size_t n, double mean, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> y = rt::white_noise(n, 1.0, rng);
  rt::add_to(y, rt::random_walk(n, 0.05, rng));
  for (double& v : y) v += mean;
  return y;
}

// ȳ = ȳ₁ + c/N from two long-double passes (the second's terms are exact:
// y_i − ȳ₁ needs < 64 bits), kept as that pair; then S_k = Σ_{i<k}(y_i − ȳ)
// serially in long double with Neumaier's compensation (plain long double
// would drift by ~1e-10 over 10^6 sums of 10^7).
struct Reference {
  long double mean = 0.0L;
  std::vector<long double> sums;
};
Reference reference(const std::vector<double>& y) {
  const auto n = static_cast<long double>(y.size());
  long double s = 0.0L;
  for (double v : y) s += v;
  const long double first = s / n;
  long double c = 0.0L;
  for (double v : y) c += v - first;
  const long double correction = c / n;
  Reference r;
  r.mean = first + correction;
  r.sums.assign(y.size() + 1, 0.0L);
  long double sum = 0.0L, compensation = 0.0L;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const long double d = (y[k] - first) - correction;
    const long double t = sum + d;
    compensation += std::abs(sum) >= std::abs(d) ? (sum - t) + d : (d - t) + sum;
    sum = t;
    r.sums[k + 1] = sum + compensation;
  }
  return r;
}

// Every stored sum to 4e-15 of the record's largest |S|: the rounding of the
// short double sums within a 256-sample block (1.1e-15 seen on 4099 samples,
// 2e-17 on 2^19 where the long-double block bases carry most of |S|; with
// the mean 10^6 the single-chain form this replaced, its mean rounded to long
// double, was ~7e-15 and ~1e-15), the mean to 1 ulp plus 1e-15 of the noise; and the copying and the
// in-place forms bit for bit the same.
void expect_matches_reference(std::size_t n, double mean, unsigned seed) {
  const std::vector<double> y = record(n, mean, seed);
  const Reference ref = reference(y);
  const ra::CentredPhase p = ra::centred_phase(y, 0.5);
  ASSERT_EQ(p.sums.size(), n + 1);
  EXPECT_EQ(p.n_samples(), n);
  EXPECT_EQ(p.tau0_s, 0.5);
  const auto ref_mean = static_cast<double>(ref.mean);
  EXPECT_NEAR(p.mean, ref_mean, 2.3e-16 * std::abs(ref_mean) + 1e-15);
  long double largest = 0.0L, worst = 0.0L;
  for (std::size_t k = 0; k <= n; ++k) {
    largest = std::max(largest, std::abs(ref.sums[k]));
    worst = std::max(worst, std::abs(p.sums[k] - ref.sums[k]));
  }
  EXPECT_LE(worst, 4e-15L * largest) << "n = " << n << ", mean = " << mean << ", largest |S| " << largest;
  std::vector<double> consumed(y);
  const ra::CentredPhase q = ra::centred_phase(std::move(consumed), 0.5);
  EXPECT_EQ(q.mean, p.mean);
  EXPECT_TRUE(q.sums == p.sums) << "n = " << n << ", mean = " << mean;
}

}  // namespace

TEST(CentredPhase, ShortRecordMatchesALongDoubleReference) {
  expect_matches_reference(1, 3.0, 1);
  expect_matches_reference(1000, 0.0, 2);
  expect_matches_reference(4099, 1e6, 3);
}

// 2^19 + 77 samples (not a multiple of the 256-sample block): two or more
// parts where the hardware has the threads.
TEST(CentredPhase, ThreadedRecordMatchesALongDoubleReference) {
  expect_matches_reference((std::size_t{1} << 19) + 77, 0.0, 4);
  expect_matches_reference((std::size_t{1} << 19) + 77, 1e6, 5);
}

TEST(CentredPhase, RefusesEmptyRecordsAndBadIntervals) {
  EXPECT_THROW(ra::centred_phase(std::vector<double>{}, 1.0), resotherm::DataError);
  EXPECT_THROW(ra::centred_phase(std::vector<double>{1.0}, -1.0), resotherm::DataError);
}
