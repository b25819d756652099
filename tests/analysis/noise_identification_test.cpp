// Power-law noise identification (noise_identification.hpp): Stable32's
// Alpha column on PHASE.DAT and the OCXO record, and simulated noise of
// known type.
#include "resotherm/analysis/noise_identification.hpp"
#include "resotherm/error.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "analysis/support/power_law_noise.hpp"
#include "analysis/support/stable32_rows.hpp"

namespace ra = resotherm::analysis;
namespace rt = resotherm::test;

namespace {

const char* const phase_tables[] = {"adev", "oadev", "mdev", "tdev", "hdev", "ohdev"};

struct Agreement {
  int acf_rows = 0, acf_agree = 0, other_rows = 0, other_agree = 0;
};

void compare(const std::vector<double>& rate, const std::string& file, bool hadamard, Agreement& a) {
  const auto rows = rt::read_stable32_rows(file);
  std::vector<std::size_t> m;
  for (const auto& r : rows) m.push_back(r.m);
  ra::NoiseIdOptions options;
  options.d_max = hadamard ? 2 : 1;
  const auto est = ra::identify_noise(rate, m, options);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool same = est[i].alpha == rows[i].alpha;
    if (est[i].method == ra::NoiseMethod::lag1_acf || est[i].method == ra::NoiseMethod::lag1_rn) {
      ++a.acf_rows;
      a.acf_agree += same;
      EXPECT_TRUE(same) << file << " m=" << rows[i].m << ": Stable32 " << rows[i].alpha << ", lag-1 ACF "
                        << est[i].alpha << " (" << est[i].alpha_float << ")";
    } else {
      ++a.other_rows;
      a.other_agree += same;
    }
  }
}

}  // namespace

// Where ≥ 30 averaged points remain (the lag-1 ACF's domain) we agree with
// Stable32 on every row (96 of 96 on these data). Below, Stable32's B1/R(n)
// rules are not published in full (it gives different α for ADEV and OADEV
// at the same τ, so it uses more than the averaged rates): we agree on 16 of
// 28 rows — all of PHASE.DAT's, and the OCXO's longest τ differ (we say
// flicker FM −1, Stable32 −2 for ADEV/HDEV and 0 for the overlapping
// statistics). Overall agreement 112/124 = 90 %, asserted ≥ 85 %.
TEST(NoiseIdentification, AgreesWithStable32AlphaColumn) {
  Agreement a;
  const std::vector<double> phase = rt::phase_dat_rates();
  const std::vector<double> ocxo = rt::ocxo_fractional_frequency();
  for (const char* stat : phase_tables) {
    const std::string s = stat;
    const bool hadamard = s == "hdev" || s == "ohdev";
    compare(phase, "phasedat/phase_dat_" + s + "_octave.txt", hadamard, a);
    compare(ocxo, "ocxo/" + s + "_octave.txt", hadamard, a);
  }
  std::printf("noise id vs Stable32: lag-1 ACF %d/%d, B1/R(n)/neighbour %d/%d\n", a.acf_agree, a.acf_rows,
              a.other_agree, a.other_rows);
  EXPECT_EQ(a.acf_rows, 96);
  EXPECT_EQ(a.acf_agree, a.acf_rows);
  EXPECT_GE(a.acf_agree + a.other_agree, 0.85 * (a.acf_rows + a.other_rows));
}

// Each power-law type simulated (Kasdin, 2^14 samples) is identified at
// m = 1, 4, 16 (≥ 1024 averaged points: the ACF's δ scatter is ~0.03, far
// from the ±0.25 rounding boundaries). Except flicker PM at m = 16: the
// m-sample averages of the rate are differences of the phase decimated by m,
// and decimation folds the flicker phase noise above the new Nyquist
// frequency into a white-PM floor (α_float 1.68 here, rounding to 2) — a
// property of the method with f_h at the original Nyquist, not a defect.
TEST(NoiseIdentification, FindsEachSimulatedPowerLaw) {
  std::mt19937_64 rng(42);
  for (int alpha : {2, 1, 0, -1, -2}) {
    const std::vector<double> y = rt::kasdin_noise(1 << 14, alpha, 1.0, rng);
    for (std::size_t m : {1, 4, 16}) {
      if (alpha == 1 && m == 16) continue;
      const auto e = ra::identify_noise_lag1(y, m, 1);
      EXPECT_EQ(e.alpha, alpha) << "m=" << m << " alpha_float=" << e.alpha_float;
      EXPECT_NEAR(e.alpha_float, alpha, 0.5) << "m=" << m;
    }
  }
}

// White and flicker PM told apart at every octave with ≥ 30 averaged points
// (2^16 Kasdin samples, three seeds; from the rates and from the running
// sums): at m ≥ 4 R(n) decides (method lag1_rn) where the ACF finds
// α_float ≥ 1, since the ACF alone has flicker PM drift towards 2 (it gets
// some of these rows wrong: counted).
TEST(NoiseIdentification, TellsWhiteFromFlickerPmAtEveryOctave) {
  int acf_alone_wrong = 0, rows = 0;
  for (int seed : {1, 2, 3}) {
    std::mt19937_64 rng(seed);
    for (int alpha : {2, 1}) {
      const std::vector<double> y = rt::kasdin_noise(1 << 16, alpha, 1.0, rng);
      std::vector<std::size_t> m;
      for (std::size_t k = 1; y.size() / k >= 30; k *= 2) m.push_back(k);
      const auto from_rates = ra::identify_noise(y, m);
      const auto from_sums = ra::identify_noise(ra::centred_phase(y, 1.0), m);
      for (std::size_t i = 0; i < m.size(); ++i) {
        const std::string where = "seed " + std::to_string(seed) + " alpha " + std::to_string(alpha) + " m=" +
                                  std::to_string(m[i]);
        EXPECT_EQ(from_rates[i].alpha, alpha) << where;
        EXPECT_EQ(from_sums[i].alpha, alpha) << where;
        if (m[i] < 4) EXPECT_EQ(from_rates[i].method, ra::NoiseMethod::lag1_acf) << where;
        acf_alone_wrong += ra::identify_noise_lag1(y, m[i]).alpha != alpha;
        ++rows;
      }
    }
  }
  std::printf("white/flicker PM rows the lag-1 ACF alone gets wrong: %d of %d\n", acf_alone_wrong, rows);
  EXPECT_GT(acf_alone_wrong, 0);
}

TEST(NoiseIdentification, HadamardRangeReachesRandomRunFm) {
  // α = −3 and −4 need a second difference: d_max = 2 (Hadamard family).
  std::mt19937_64 rng(5);
  const std::vector<double> rw = rt::random_walk(1 << 14, 1.0, rng);
  std::vector<double> run(rw.size());
  double acc = 0;
  for (std::size_t i = 0; i < rw.size(); ++i) run[i] = acc += rw[i];
  EXPECT_EQ(ra::identify_noise_lag1(run, 4, 2).alpha, -4);
  EXPECT_EQ(ra::identify_noise_lag1(run, 4, 1).alpha, -2) << "the Allan family stops at its own limit";
}

TEST(NoiseIdentification, FallsBackToB1AndThenToTheNeighbour) {
  std::mt19937_64 rng(11);
  const std::vector<double> white = rt::white_noise(600, 1.0, rng);
  const std::vector<std::size_t> m = {1, 2, 4, 8, 16, 32, 64, 128};
  const auto est = ra::identify_noise(white, m);
  // 600/16 = 37 points: ACF; 600/32 = 18: B1; 600/64 = 9: B1; 600/128 = 4: neighbour.
  EXPECT_EQ(est[4].method, ra::NoiseMethod::lag1_acf);
  EXPECT_EQ(est[5].method, ra::NoiseMethod::b1_ratio);
  EXPECT_EQ(est[6].method, ra::NoiseMethod::b1_ratio);
  EXPECT_EQ(est[7].method, ra::NoiseMethod::neighbour);
  EXPECT_EQ(est[7].alpha, est[6].alpha);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(est[i].alpha, 0) << "m=" << m[i];
  EXPECT_EQ(ra::alphas(est).size(), m.size());
  EXPECT_THROW(ra::identify_noise_lag1(white, 300), resotherm::DataError);
  EXPECT_THROW(ra::identify_noise_b1(white, 200), resotherm::DataError);
}

TEST(NoiseIdentification, ARecordTooShortForAnyReferenceGivesWhiteNoiseNotARecursion) {
  // Found by fuzz/analysis_fuzz: with fewer than 8 samples even the fallback
  // factor (m = 1) has too few points; it recursed without end.
  const std::vector<double> y = {1.0, 3.0, 2.0, 5.0, 4.0};
  const std::vector<std::size_t> m = {1, 2};
  for (const auto& est : {ra::identify_noise(y, m), ra::identify_noise(ra::centred_phase(y, 1.0), m)}) {
    ASSERT_EQ(est.size(), 2u);
    EXPECT_EQ(est[0].method, ra::NoiseMethod::neighbour);
    EXPECT_EQ(est[0].alpha, 0);
    EXPECT_EQ(est[1].alpha, 0);
  }
}

TEST(NoiseIdentification, B1SeparatesWhiteFromRandomWalkFm) {
  std::mt19937_64 rng(3);
  EXPECT_EQ(ra::identify_noise_b1(rt::white_noise(4096, 1.0, rng), 256).alpha, 0);
  EXPECT_EQ(ra::identify_noise_b1(rt::random_walk(4096, 1.0, rng), 256).alpha, -2);
  // White PM (differenced white noise): B1 says μ = −2, R(n) says white PM.
  const std::vector<double> x = rt::white_noise(4097, 1.0, rng);
  std::vector<double> y(4096);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = x[i + 1] - x[i];
  EXPECT_EQ(ra::identify_noise_b1(y, 256).alpha, 2);
}

namespace {

// The running-sum form against the rate form on the same record and grid:
// same method, α and d everywhere; δ to `tol` (block means from differences
// of the sums carry an absolute error ~1e-16·max|S|).
void expect_same_from_sums(const std::vector<double>& y, const std::vector<std::size_t>& m, int d_max, double tol,
                           const std::string& what) {
  ra::NoiseIdOptions options;
  options.d_max = d_max;
  const auto from_rates = ra::identify_noise(y, m, options);
  const auto from_sums = ra::identify_noise(ra::centred_phase(y, 1.0), m, options);
  ASSERT_EQ(from_sums.size(), m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(from_sums[i].m, m[i]) << what;
    EXPECT_EQ(from_sums[i].method, from_rates[i].method) << what << " m=" << m[i];
    EXPECT_EQ(from_sums[i].alpha, from_rates[i].alpha) << what << " m=" << m[i];
    EXPECT_EQ(from_sums[i].d, from_rates[i].d) << what << " m=" << m[i];
    EXPECT_NEAR(from_sums[i].delta, from_rates[i].delta, tol) << what << " m=" << m[i];
    EXPECT_NEAR(from_sums[i].alpha_float, from_rates[i].alpha_float, 2 * tol) << what << " m=" << m[i];
  }
}

std::vector<std::size_t> octaves_to(std::size_t n) {
  std::vector<std::size_t> m;
  for (std::size_t k = 1; k <= n / 4; k *= 2) m.push_back(k);
  return m;
}

}  // namespace

// What `resotherm adev` uses: the same identification from the centred
// running sums, every octave (ACF, B1/R(n) and neighbour rows alike).
TEST(NoiseIdentification, FromRunningSumsAgreesWithTheRates) {
  const std::vector<double> phase = rt::phase_dat_rates();
  const std::vector<double> ocxo = rt::ocxo_fractional_frequency();
  for (int d_max : {1, 2}) {
    expect_same_from_sums(phase, octaves_to(phase.size()), d_max, 1e-9, "PHASE.DAT");
    expect_same_from_sums(ocxo, octaves_to(ocxo.size()), d_max, 1e-9, "OCXO");
  }
  std::mt19937_64 rng(42);
  for (int alpha : {2, 1, 0, -1, -2}) {
    const std::vector<double> y = rt::kasdin_noise(1 << 14, alpha, 1.0, rng);
    expect_same_from_sums(y, octaves_to(y.size()), 1, 1e-9, "alpha " + std::to_string(alpha));
  }
  // White PM: the B1 rows need R(n) to split it from flicker PM.
  const std::vector<double> x = rt::white_noise(4097, 1.0, rng);
  std::vector<double> y(4096);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = x[i + 1] - x[i];
  expect_same_from_sums(y, octaves_to(y.size()), 1, 1e-9, "white PM");
  // Random run FM (the Hadamard family's second difference): the sums grow
  // as N^2.5 here, so δ keeps fewer digits.
  const std::vector<double> rw = rt::random_walk(1 << 14, 1.0, rng);
  std::vector<double> run(rw.size());
  double acc = 0;
  for (std::size_t i = 0; i < rw.size(); ++i) run[i] = acc += rw[i];
  expect_same_from_sums(run, octaves_to(run.size()), 2, 1e-4, "random run");
}

// A record long enough (2^19 + 4321 samples) for the threaded sweep, whose
// ranges split every factor's blocks: white FM, a random walk and a drift
// of 5σ over the record. δ to 1e-9 as above (1.5e-13 seen).
TEST(NoiseIdentification, FromRunningSumsOnALongRecordAgreesWithTheRates) {
  std::mt19937_64 rng(7);
  const std::size_t n = (std::size_t{1} << 19) + 4321;
  std::vector<double> y = rt::white_noise(n, 1.0, rng);
  rt::add_to(y, rt::random_walk(n, 0.01, rng));
  for (std::size_t i = 0; i < n; ++i) y[i] += 5.0 + 1e-5 * static_cast<double>(i);
  for (int d_max : {1, 2}) expect_same_from_sums(y, octaves_to(n), d_max, 1e-9, "long record");
}
