// The total family and Thêo1 (total_deviation.hpp, theo1.hpp, total_edf.hpp)
// against Stable32's tables (shared/data/allan-reference: PHASE.DAT, the
// OCXO, the Cs 5071A, the GPS receiver and the counter's noise floor) and
// against the NIST SP 1065 formulas written out below as plain loops.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "analysis/stable32_reference.hpp"
#include "analysis/support/power_law_noise.hpp"
#include "analysis/support/stable32_chi2.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/theo1.hpp"
#include "resotherm/analysis/total_deviation.hpp"
#include "resotherm/analysis/total_edf.hpp"
#include "resotherm/error.hpp"
#include "../../src/analysis/subsequence_lag_sums.hpp"  // which path a grid takes

namespace resotherm::analysis {
namespace {

using test::read_stable32;
using test::shared_data;
using test::Stable32Row;

std::string ref_file(const std::string& rel) { return shared_data("allan-reference/" + rel); }

// One number per non-comment line of a (possibly gzipped) file, via zlib.
std::vector<double> read_numbers(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  EXPECT_NE(f, nullptr) << path;
  std::vector<double> v;
  if (!f) return v;
  char line[256];
  while (gzgets(f, line, sizeof line))
    if (line[0] != '#' && line[0] != '\n' && line[0] != '\r') v.push_back(std::stod(line));
  gzclose(f);
  return v;
}

// Phase x (s, τ0 = 1 s) to rate samples y = Δx/τ0.
std::vector<double> rates_of_phase(const std::vector<double>& x) {
  std::vector<double> y(x.size() - 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) y[i] = x[i + 1] - x[i];
  return y;
}

std::vector<std::size_t> factors(const std::vector<Stable32Row>& rows) {
  std::vector<std::size_t> m;
  for (const auto& r : rows) m.push_back(r.m);
  return m;
}

// σ within half a unit of Stable32's last printed digit (+1e-7 relative for
// its own rounding, as in allan_deviation_reference_test.cpp), τ and the
// number of terms exact. `scale` multiplies ours first (bias corrections).
void expect_table(const DeviationResult& r, const std::vector<Stable32Row>& rows, double relative = 1e-7,
                  const std::vector<double>& scale = {}) {
  ASSERT_EQ(r.m.size(), rows.size());
  ASSERT_FALSE(rows.empty());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("m = " + std::to_string(rows[i].m));
    EXPECT_EQ(r.m[i], rows[i].m);
    EXPECT_NEAR(r.tau_s[i], rows[i].tau_s, 0.5e-4 * rows[i].tau_s);  // Tau printed to 5 digits
    if (r.statistic == Statistic::theo1)  // '#' printed like 1.0050e+05: to its 5 digits
      EXPECT_NEAR(static_cast<double>(r.n_terms[i]), static_cast<double>(rows[i].n_terms),
                  0.5e-4 * static_cast<double>(rows[i].n_terms) + 0.5);
    else
      EXPECT_EQ(r.n_terms[i], rows[i].n_terms);
    const double ours = r.deviation[i] * (scale.empty() ? 1.0 : scale[i]);
    EXPECT_NEAR(ours, rows[i].sigma, rows[i].sigma_half_unit + relative * rows[i].sigma);
  }
}

DeviationResult of_table(Statistic stat, const std::vector<double>& y, const std::vector<Stable32Row>& rows) {
  return deviation(stat, centred_phase(y, 1.0), factors(rows));
}

// Stable32's bounds from our edf and its σ: exact χ² for edf ≤ 100, its own
// large-edf approximation above (stable32_chi2.hpp, as confidence_test.cpp).
ConfidenceInterval stable32_bounds(double sigma, double edf) {
  if (edf <= 100) return chi2_interval(sigma, edf, stable32_confidence);
  const double tail = (1 - stable32_confidence) / 2;
  return {sigma * std::sqrt(edf / test::stable32_chi2_quantile_large_edf(1 - tail, edf)),
          sigma * std::sqrt(edf / test::stable32_chi2_quantile_large_edf(tail, edf))};
}

// Relative error of our interval's half-widths against Stable32's printed
// Min/Max Sigma (the half-width goes as 1/√edf: a relative edf error e shows
// as e/2 here; the print alone allows ~1e-4/(half-width/σ)).
double halfwidth_error(const Stable32Row& row, double edf) {
  const ConfidenceInterval ci = stable32_bounds(row.sigma, edf);
  const double lo = std::abs((row.sigma - ci.low) / (row.sigma - row.min_sigma) - 1);
  const double hi = std::abs((ci.high - row.sigma) / (row.max_sigma - row.sigma) - 1);
  return std::max(lo, hi);
}

// Printed digits: Min/Max Sigma to 1.5e-4 relative + 1e-4 of their distance
// from σ (confidence_test.cpp's tolerance: Stable32's 5-digit print).
void expect_bounds_printed(const Stable32Row& row, double edf) {
  const ConfidenceInterval ci = stable32_bounds(row.sigma, edf);
  const auto tol = [&](double b) { return 1.5e-4 + 1e-4 * std::abs(b / row.sigma - 1); };
  EXPECT_NEAR(ci.low / row.min_sigma, 1, tol(row.min_sigma)) << "edf " << edf;
  EXPECT_NEAR(ci.high / row.max_sigma, 1, tol(row.max_sigma)) << "edf " << edf;
}

// ---------------------------------------------------------------- totdev

TEST(TotdevStable32, PhaseDatAllAndOctaveTablesWithIntervals) {
  const auto y = test::phase_dat_frequency();
  expect_table(of_table(Statistic::totdev, y, read_stable32(ref_file("phasedat/phase_dat_totdev.txt"))),
               read_stable32(ref_file("phasedat/phase_dat_totdev.txt")));
  const auto rows = read_stable32(ref_file("phasedat/phase_dat_totdev_octave.txt"));
  // The default grid is Stable32's: octave up to N/2 (m = 256 of 1000).
  expect_table(deviation(Statistic::totdev, y, 1.0), rows);
  for (const auto& row : rows) {  // all α = 0: 1.5·N/m
    SCOPED_TRACE("m = " + std::to_string(row.m));
    expect_bounds_printed(row, total_edf(Statistic::totdev, row.alpha, row.m, y.size()));
  }
}

TEST(TotdevStable32, OcxoAllTauAndTheOtherRunsOctaveTable) {
  const auto y = test::ocxo_fractional_frequency();
  const auto all = read_stable32(ref_file("ocxo/stable32_totdev_alltau.txt"));
  ASSERT_GT(all.size(), 300u);
  expect_table(of_table(Statistic::totdev, y, all), all);
  // The octave tables are from another run of slightly different input
  // (allan_deviation_reference_test.cpp: 4.9e-4 at m = 1 already). Its
  // flicker and random-walk FM rows are bias-corrected (m = 512, α = −2:
  // 0.97 % — 4× that inconsistency — that the correction removes).
  const auto octave = read_stable32(ref_file("ocxo/totdev_octave.txt"));
  std::vector<double> unbias;
  for (const auto& row : octave) unbias.push_back(1.0 / totdev_bias_factor(row.alpha, row.m, y.size()));
  const auto r = of_table(Statistic::totdev, y, octave);
  expect_table(r, octave, 2.5e-3, unbias);
  EXPECT_GT(std::abs(r.deviation[9] / octave[9].sigma - 1), 0.009);  // m = 512 without the correction
}

TEST(TotdevStable32, CaesiumClockAllTauAndDecadeWithIntervals) {
  const auto y = rates_of_phase(read_numbers(ref_file("Cs5071A/5071A_phase.txt.gz")));
  ASSERT_EQ(y.size(), 556989u);
  const auto phase = centred_phase(y, 1.0);
  const auto all = read_stable32(ref_file("Cs5071A/totdev_all.txt"));
  ASSERT_GT(all.size(), 300u);
  expect_table(deviation(Statistic::totdev, phase, factors(all)), all);
  const auto decade = read_stable32(ref_file("Cs5071A/totdev_decade.txt"));
  expect_table(deviation(Statistic::totdev, phase, factors(decade)), decade);
  for (const auto& row : decade) {  // α = 0 throughout
    SCOPED_TRACE("m = " + std::to_string(row.m));
    expect_bounds_printed(row, total_edf(Statistic::totdev, row.alpha, row.m, y.size()));
  }
}

// GPS and counter tables: α = 0 rows to the printed digits; the phase-noise
// rows (α = 2, 1), where SP 1065 has no totvar edf and we use its Table 5
// (as allantools), differ from Stable32's by up to the stated amount.
void gps_or_counter(const std::string& data, const std::string& table, std::size_t n, double worst_phase_noise) {
  const auto y = rates_of_phase(read_numbers(ref_file(data)));
  ASSERT_EQ(y.size(), n);
  const auto rows = read_stable32(ref_file(table));
  expect_table(of_table(Statistic::totdev, y, rows), rows);
  double worst = 0;
  for (const auto& row : rows) {
    SCOPED_TRACE("m = " + std::to_string(row.m));
    const double edf = total_edf(Statistic::totdev, row.alpha, row.m, y.size());
    if (row.alpha <= 0) {
      expect_bounds_printed(row, edf);
      continue;
    }
    worst = std::max(worst, halfwidth_error(row, edf));
  }
  EXPECT_LT(worst, worst_phase_noise);
  EXPECT_GT(worst, 0.3 * worst_phase_noise) << "the stated disagreement should show";
}

TEST(TotdevStable32, GpsReceiverOctave) {
  gps_or_counter("gps/gps_1pps_phase_data.txt.gz", "gps/stable32_TOTDEV_octave.txt", 241217, 0.03);
}

TEST(TotdevStable32, CounterNoiseFloor) { gps_or_counter("tic/tic_phase.txt", "tic/tic_totdev.txt", 55687, 0.012); }

// ---------------------------------------------------------------- mtotdev, ttotdev

TEST(MtotdevStable32, PhaseDatOctaveDecadeAndAlpha0Tables) {
  const auto y = test::phase_dat_frequency();
  for (const char* file : {"phase_dat_mtotdev_octave.txt", "phase_dat_mtotdev_decade.txt",
                           "phase_dat_mtotdev_octave_alpha0.txt"}) {
    SCOPED_TRACE(file);
    const auto rows = read_stable32(ref_file(std::string("phasedat/") + file));
    expect_table(of_table(Statistic::mtotdev, y, rows), rows);
    // m < 10: Stable32's interval is Greenhall–Riley's for MVAR (half-widths
    // within 1 %). m ≥ 10: SP 1065's mtot edf is 19–35 % below Stable32's,
    // our half-widths 8–25 % wider.
    for (const auto& row : rows) {
      SCOPED_TRACE("m = " + std::to_string(row.m));
      const double edf = total_edf(Statistic::mtotdev, row.alpha, row.m, y.size());
      if (row.m < 10) {
        EXPECT_LT(halfwidth_error(row, edf), 0.01);
      } else {
        EXPECT_GT(halfwidth_error(row, edf), 0.08);
        EXPECT_LT(halfwidth_error(row, edf), 0.25);
      }
    }
  }
  // Our default grid is that of the octave table (to m = 256 ≤ (N+1)/3).
  EXPECT_EQ(deviation(Statistic::mtotdev, y, 1.0).m.back(), 256u);
}

TEST(MtotdevStable32, TimeTotalTablesAreTauOverRoot3) {
  const auto y = test::phase_dat_frequency();
  for (const char* file : {"phase_dat_ttotdev_octave.txt", "phase_dat_ttotdev_decade.txt"}) {
    SCOPED_TRACE(file);
    const auto rows = read_stable32(ref_file(std::string("phasedat/") + file));
    expect_table(of_table(Statistic::ttotdev, y, rows), rows);
  }
}

// The all-τ tables are Stable32 1.53's: every value is the v1.60 tables'
// times a factor that depends only on the row's α, 1.17040 at α = 0 and
// 1.09765 at α = 1 (a bias removal v1.60 dropped; the published NBS table's
// MTOTDEV, 2.418528e-01 at τ = 1, is v1.53's; v1.60 prints 2.0664e-01 there).
// Only those ratios are asserted: constant to the print over all 158 rows.
TEST(MtotdevStable32, Version153AllTauTablesDifferByOneFactorPerAlpha) {
  const auto y = test::phase_dat_frequency();
  const auto phase = centred_phase(y, 1.0);
  for (auto [stat, file] : {std::pair{Statistic::mtotdev, "phase_dat_mtotdev.txt"},
                            std::pair{Statistic::ttotdev, "phase_dat_ttotdev_all.txt"}}) {
    SCOPED_TRACE(file);
    const auto rows = read_stable32(ref_file(std::string("phasedat/") + file));
    ASSERT_GT(rows.size(), 150u);
    const auto r = deviation(stat, phase, factors(rows));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(r.n_terms[i], rows[i].n_terms);
      ASSERT_TRUE(rows[i].alpha == 0 || rows[i].alpha == 1);
      const double factor = rows[i].alpha == 0 ? 1.17040 : 1.09765;
      EXPECT_NEAR(rows[i].sigma / r.deviation[i], factor, factor * 1.5e-5 + rows[i].sigma_half_unit / r.deviation[i])
          << "m = " << rows[i].m;
    }
  }
}

// ---------------------------------------------------------------- htotdev

TEST(HtotdevStable32, RawAndBiasCorrectedOctaveTables) {
  const auto y = test::phase_dat_frequency();
  // Without the bias correction (Stable32 run on the frequency form).
  const auto raw_rows = read_stable32(ref_file("phasedat/phase_dat_htotdev_octave_nobias.txt"));
  const auto raw = of_table(Statistic::htotdev, y, raw_rows);
  expect_table(raw, raw_rows);
  // With it: σ/√(1 + a(α)) for m ≥ 2 (a = −0.005 for the table's α = 0);
  // m = 1 is the overlapping HDEV, uncorrected.
  const auto rows = read_stable32(ref_file("phasedat/phase_dat_htotdev_octave.txt"));
  std::vector<double> scale;
  for (const auto& row : rows) scale.push_back(row.m == 1 ? 1.0 : 1.0 / htotdev_bias_factor(row.alpha));
  expect_table(of_table(Statistic::htotdev, y, rows), rows, 1e-7, scale);
  EXPECT_NEAR(raw.deviation[0], 2.943883e-01, 0.5e-7);  // the NBS table's overlapping HDEV at τ = 1
  // Intervals: m = 16 (≥ 10, α = 0) Howe's Htot edf, 110.0, half-widths
  // within 0.8 % (Stable32's large-edf χ² approximation starts at 100 and
  // may or may not be used this close to it); below m = 10 SP 1065 Table 5,
  // within 1.5 %.
  for (const auto* table : {&rows, &raw_rows})
    for (const auto& row : *table) {
      SCOPED_TRACE("m = " + std::to_string(row.m) + " alpha = " + std::to_string(row.alpha));
      const double edf = total_edf(Statistic::htotdev, row.alpha, row.m, y.size());
      EXPECT_LT(halfwidth_error(row, edf), row.m >= 10 && row.alpha == 0 ? 0.008 : 0.015);
    }
}

// ---------------------------------------------------------------- Thêo1

TEST(Theo1Stable32, Alpha0TablesAllTauAndDecade) {
  const auto y = test::phase_dat_frequency();
  for (const char* file : {"phase_dat_theo1_alpha0.txt", "phase_dat_theo1_alpha0_decade.txt"}) {
    SCOPED_TRACE(file);
    const auto rows = read_stable32(ref_file(std::string("phasedat/") + file));
    // The Tau column is 0.75·m·τ0, the '#' (N+1−m)·m/2.
    expect_table(of_table(Statistic::theo1, y, rows), rows);
  }
}

// Stable32's "Alpha = 1" table is the α = 0 one times one constant,
// 0.77640 (a bias removal for flicker PM whose formula we do not have): the
// ratio is asserted constant, not implemented.
TEST(Theo1Stable32, Alpha1TableIsTheRawOneTimesAConstantNotImplemented) {
  const auto y = test::phase_dat_frequency();
  const auto rows = read_stable32(ref_file("phasedat/phase_dat_theo1.txt"));
  const auto r = of_table(Statistic::theo1, y, rows);
  for (std::size_t i = 0; i < rows.size(); ++i)
    EXPECT_NEAR(rows[i].sigma / r.deviation[i], 0.77640, 0.77640 * 2e-5 + rows[i].sigma_half_unit / r.deviation[i])
        << "m = " << rows[i].m;
}

TEST(Theo1Grid, EvenFactorsFromTenAndTauIsThreeQuartersOfM) {
  const std::size_t n = 1000;
  EXPECT_EQ(n_terms(Statistic::theo1, n, 10), (n + 1 - 10) * 5);
  EXPECT_EQ(n_terms(Statistic::theo1, n, 11), 0u);
  EXPECT_EQ(n_terms(Statistic::theo1, n, 8), 0u);
  EXPECT_EQ(max_averaging_factor(Statistic::theo1, n), 1000u);
  EXPECT_EQ(averaging_factors(parse_tau_spec("decade"), Statistic::theo1, n, 1.0),
            (std::vector<std::size_t>{10, 20, 40, 100, 200, 400, 1000}));
  EXPECT_EQ(averaging_factors(parse_tau_spec("7.5,75"), Statistic::theo1, n, 1.0), (std::vector<std::size_t>{10, 100}));
  EXPECT_THROW(averaging_factors(parse_tau_spec("8"), Statistic::theo1, n, 1.0), resotherm::DataError);  // m = 10.67 -> 11, odd
  EXPECT_THROW(averaging_factors(parse_tau_spec("6"), Statistic::theo1, n, 1.0), resotherm::DataError);  // m = 8
  const auto all = averaging_factors(parse_tau_spec("all"), Statistic::theo1, n, 1.0);
  EXPECT_EQ(all.size(), 496u);  // 10, 12, …, 1000
  const std::size_t odd[] = {11};
  EXPECT_THROW(deviation(Statistic::theo1, centred_phase(test::phase_dat_frequency(), 1.0), odd), resotherm::DataError);
}

// ------------------------------------------- the SP 1065 formulas, written out

// White FM plus random-walk FM plus a frequency offset: every term of the
// family sees something (the offset tests the removal of the mean).
std::vector<double> white_plus_random_walk(std::size_t n, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> g;
  std::vector<double> y(n);
  double walk = 0;
  for (auto& v : y) {
    walk += 0.05 * g(gen);
    v = 3.0 + g(gen) + walk;
  }
  return y;
}

using ld = long double;

std::vector<ld> phase_of(const std::vector<double>& y) {  // x_0 = 0, x_{i+1} = x_i + y_i (τ0 = 1)
  std::vector<ld> x(y.size() + 1, 0.0L);
  for (std::size_t i = 0; i < y.size(); ++i) x[i + 1] = x[i] + y[i];
  return x;
}

// eq. (25), 1-based as printed: x*_{1−j} = 2x_1 − x_{1+j}, x*_{N+j} = 2x_N − x_{N−j}.
ld direct_totdev(const std::vector<double>& y, std::size_t m) {
  const auto x = phase_of(y);
  const long n = static_cast<long>(x.size());  // N phase points
  const auto xs = [&](long i) -> ld {           // 1-based x*
    if (i < 1) return 2 * x[0] - x[static_cast<std::size_t>(2 - i - 1)];
    if (i > n) return 2 * x[n - 1] - x[static_cast<std::size_t>(2 * n - i - 1)];
    return x[static_cast<std::size_t>(i - 1)];
  };
  ld sum = 0;
  const long mm = static_cast<long>(m);
  for (long i = 2; i <= n - 1; ++i) {
    const ld d = xs(i - mm) - 2 * xs(i) + xs(i + mm);
    sum += d * d;
  }
  return std::sqrt(sum / (2.0L * mm * mm * (n - 2)));
}

// §5.2.12/5.2.14: detrend a 3m-point subsequence by its half means, extend
// it to 9m points by uninverted even reflection, average the 6m squared
// m-averaged second differences.
ld direct_subsequence(std::vector<ld> s, std::size_t m) {
  const std::size_t L = 3 * m, h1 = L / 2, h2 = (L + 1) / 2;
  ld mean1 = 0, mean2 = 0;
  for (std::size_t k = 0; k < h1; ++k) mean1 += s[k] / h1;
  for (std::size_t k = h2; k < L; ++k) mean2 += s[k] / h1;
  const ld slope = (mean2 - mean1) / (L % 2 ? 0.5L * (L - 1) + 1 : 0.5L * L);
  for (std::size_t k = 0; k < L; ++k) s[k] -= slope * k;
  std::vector<ld> ext;
  for (std::size_t k = L; k-- > 0;) ext.push_back(s[k]);
  for (std::size_t k = 0; k < L; ++k) ext.push_back(s[k]);
  for (std::size_t k = L; k-- > 0;) ext.push_back(s[k]);
  ld sum = 0;
  for (std::size_t j = 0; j < 6 * m; ++j) {
    ld a = 0, b = 0, c = 0;
    for (std::size_t k = 0; k < m; ++k) {
      a += ext[j + k] / m;
      b += ext[j + m + k] / m;
      c += ext[j + 2 * m + k] / m;
    }
    sum += (a - 2 * b + c) * (a - 2 * b + c);
  }
  return sum / (6 * m);
}

ld direct_mtotdev(const std::vector<double>& y, std::size_t m) {  // eq. (27)
  const auto x = phase_of(y);
  const std::size_t count = x.size() - 3 * m + 1;
  ld sum = 0;
  for (std::size_t n = 0; n < count; ++n)
    sum += direct_subsequence(std::vector<ld>(x.begin() + n, x.begin() + n + 3 * m), m);
  return std::sqrt(sum / (2.0L * m * m * count));
}

ld direct_htotdev(const std::vector<double>& y, std::size_t m) {
  const std::size_t count = y.size() - 3 * m + 1;
  ld sum = 0;
  for (std::size_t n = 0; n < count; ++n)
    sum += direct_subsequence(std::vector<ld>(y.begin() + n, y.begin() + n + 3 * m), m);
  return std::sqrt(sum / (6.0L * count));
}

ld direct_theo1(const std::vector<double>& y, std::size_t m) {  // eq. (29), τ0 = 1
  const auto x = phase_of(y);
  const std::size_t n = x.size(), h = m / 2;
  ld sum = 0;
  for (std::size_t i = 0; i + m < n; ++i)
    for (std::size_t d = 0; d < h; ++d) {
      const ld t = (x[i] - x[i + h - d]) + (x[i + m] - x[i + h + d]);
      sum += t * t / (h - d);
    }
  return std::sqrt(sum / (0.75L * (n - m) * m * m));
}

TEST(TotalFamilyDirect, EveryStatisticEqualsTheFormulasTo1e9) {
  const auto y = white_plus_random_walk(600, 7);
  const auto phase = centred_phase(y, 1.0);
  const std::vector<std::size_t> m = {1, 2, 3, 4, 5, 7, 10, 16, 31, 64, 100, 199};
  for (std::size_t k : m) {
    SCOPED_TRACE("m = " + std::to_string(k));
    const std::size_t one[] = {k};
    const auto rel = [](double ours, ld direct) { return std::abs(ours / static_cast<double>(direct) - 1); };
    EXPECT_LT(rel(deviation(Statistic::totdev, phase, one).deviation[0], direct_totdev(y, k)), 1e-9);
    EXPECT_LT(rel(deviation(Statistic::mtotdev, phase, one).deviation[0], direct_mtotdev(y, k)), 1e-9);
    EXPECT_LT(rel(deviation(Statistic::ttotdev, phase, one).deviation[0],
                  direct_mtotdev(y, k) * static_cast<ld>(k) / std::sqrt(3.0L)),
              1e-9);
    if (k > 1) {  // m = 1 is the overlapping HDEV (tested in allan_deviation_test.cpp)
      EXPECT_LT(rel(deviation(Statistic::htotdev, phase, one).deviation[0], direct_htotdev(y, k)), 1e-9);
    }
  }
  for (std::size_t k : {10, 12, 30, 64, 200, 598, 600}) {
    SCOPED_TRACE("theo1 m = " + std::to_string(k));
    const std::size_t one[] = {k};
    EXPECT_LT(std::abs(deviation(Statistic::theo1, phase, one).deviation[0] / static_cast<double>(direct_theo1(y, k)) - 1),
              1e-9);
  }
}

TEST(TotalFamilyDirect, OddLengthsAndTheLongestFactors) {
  // Odd 3m (the half means skip the middle point) and the last factor each
  // statistic allows, on a record of odd length.
  const auto y = white_plus_random_walk(301, 11);
  const auto phase = centred_phase(y, 1.0);
  for (std::size_t k : {1, 3, 33, 99, 100, 150}) {
    SCOPED_TRACE("m = " + std::to_string(k));
    const std::size_t one[] = {k};
    EXPECT_LT(std::abs(deviation(Statistic::totdev, phase, one).deviation[0] / static_cast<double>(direct_totdev(y, k)) - 1),
              1e-9);
    if (k <= max_averaging_factor(Statistic::mtotdev, y.size())) {
      EXPECT_LT(
          std::abs(deviation(Statistic::mtotdev, phase, one).deviation[0] / static_cast<double>(direct_mtotdev(y, k)) - 1),
          1e-9);
    }
    if (k > 1 && k <= max_averaging_factor(Statistic::htotdev, y.size())) {
      EXPECT_LT(
          std::abs(deviation(Statistic::htotdev, phase, one).deviation[0] / static_cast<double>(direct_htotdev(y, k)) - 1),
          1e-9);
    }
  }
  EXPECT_EQ(max_averaging_factor(Statistic::totdev, 301), 150u);
  EXPECT_EQ(max_averaging_factor(Statistic::mtotdev, 301), 100u);   // 302 − 300 = 2 terms
  EXPECT_EQ(n_terms(Statistic::mtotdev, 301, 100), 3u);
  EXPECT_EQ(max_averaging_factor(Statistic::htotdev, 301), 100u);
  EXPECT_EQ(n_terms(Statistic::htotdev, 301, 100), 2u);
}

TEST(TotalFamilyDirect, ExtendedReachTakesTotdevToNAndTheo1DownToTwo) {
  // allantools' ranges (Reach::extended): the same formulas, further out;
  // the standard reach (Stable32's, the default) still refuses them.
  const auto y = white_plus_random_walk(301, 5);
  const auto phase = centred_phase(y, 1.0);
  const DeviationOptions wide{.reach = Reach::extended};
  EXPECT_EQ(max_averaging_factor(Statistic::totdev, 301, Reach::extended), 301u);
  EXPECT_EQ(max_averaging_factor(Statistic::theo1, 301, Reach::extended), 300u);
  EXPECT_EQ(max_averaging_factor(Statistic::theo1, 9, Reach::extended), 8u);
  for (std::size_t k : {151, 200, 300, 301}) {
    SCOPED_TRACE("totdev m = " + std::to_string(k));
    const std::size_t one[] = {k};
    const auto r = deviation(Statistic::totdev, phase, one, wide);
    EXPECT_EQ(r.n_terms[0], 300u);
    EXPECT_LT(std::abs(r.deviation[0] / static_cast<double>(direct_totdev(y, k)) - 1), 1e-9);
    EXPECT_THROW(deviation(Statistic::totdev, phase, one), resotherm::DataError);
  }
  for (std::size_t k : {2, 4, 6, 8}) {
    SCOPED_TRACE("theo1 m = " + std::to_string(k));
    const std::size_t one[] = {k};
    const auto r = deviation(Statistic::theo1, phase, one, wide);
    EXPECT_EQ(r.n_terms[0], (301 + 1 - k) * (k / 2));
    EXPECT_EQ(r.tau_s[0], 0.75 * static_cast<double>(k));
    EXPECT_LT(std::abs(r.deviation[0] / static_cast<double>(direct_theo1(y, k)) - 1), 1e-9);
    EXPECT_THROW(deviation(Statistic::theo1, phase, one), resotherm::DataError);
    EXPECT_EQ(n_terms(Statistic::theo1, 301, k), 0u);
  }
  const std::size_t odd[] = {7};
  EXPECT_THROW(deviation(Statistic::theo1, phase, odd, wide), resotherm::DataError);
  // Inside the standard range both reaches give the same bits.
  const std::vector<std::size_t> inside = {10, 64, 150};
  EXPECT_EQ(deviation(Statistic::totdev, phase, inside).deviation, deviation(Statistic::totdev, phase, inside, wide).deviation);
  EXPECT_EQ(deviation(Statistic::theo1, phase, inside).deviation, deviation(Statistic::theo1, phase, inside, wide).deviation);
}

TEST(TotalFamilyDirect, TotdevReadsItsReflectionsAcrossManyChunksOfTerms) {
  // The terms go to jobs in chunks of 2^15 values of i; the reflections
  // x*_{i±m} are formed where read, for stretches reaching over several
  // chunks, on one side or (m > N/2) both, and for doubling chains of m.
  const auto y = white_plus_random_walk(100003, 8);
  const auto phase = centred_phase(y, 1.0);
  const std::vector<std::size_t> m = {1, 5000, 10000, 20000, 40000, 50001, 70000, 100003};
  const auto r = deviation(Statistic::totdev, phase, m, {.reach = Reach::extended});
  // Phase data take the same path, with their own sums.
  std::vector<double> x(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) x[i + 1] = x[i] + y[i];
  const auto of_x = phase_deviation(Statistic::totdev, x, 1.0, m, {.reach = Reach::extended});
  EXPECT_EQ(of_x.n_terms, r.n_terms);
  for (std::size_t i = 0; i < m.size(); ++i) {
    SCOPED_TRACE("m = " + std::to_string(m[i]));
    EXPECT_EQ(r.n_terms[i], y.size() - 1);
    EXPECT_LT(std::abs(r.deviation[i] / static_cast<double>(direct_totdev(y, m[i])) - 1), 1e-9);
    EXPECT_LT(std::abs(of_x.deviation[i] / r.deviation[i] - 1), 1e-12);
  }
}

TEST(TotalFamilyDirect, Theo1OfManyFactorsFromLagProductsEqualsTheDirectSums) {
  // A grid such as --taus all takes Thêo1's sums from lag products of S
  // (theo1_lag_sums.hpp), whose expanded squares cancel by up to (N/m)³ on
  // random-walk FM: against the direct sums of one factor at a time, and
  // against the formula (eq. (29)) itself.
  std::mt19937_64 gen(21);
  std::normal_distribution<double> g;
  std::vector<double> walk(2001);
  double w = 0;
  for (auto& v : walk) v = 100.0 + (w += g(gen));  // random-walk FM on an offset
  for (const auto& y : {white_plus_random_walk(2001, 4), walk}) {
    const auto phase = centred_phase(y, 1.0);
    std::vector<std::size_t> m;
    for (std::size_t k = 2; k <= 2000; k += 2) m.push_back(k);
    const DeviationOptions wide{.reach = Reach::extended};
    const auto grid = deviation(Statistic::theo1, phase, m, wide);
    double worst = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const std::size_t one[] = {m[i]};
      worst = std::max(worst, std::abs(grid.deviation[i] / deviation(Statistic::theo1, phase, one, wide).deviation[0] - 1));
      if (i % 97 == 0) {
        SCOPED_TRACE("m = " + std::to_string(m[i]));
        EXPECT_LT(std::abs(grid.deviation[i] / static_cast<double>(direct_theo1(y, m[i])) - 1), 1e-9);
      }
    }
    EXPECT_LT(worst, 1e-13);
    // The lags' partial sums are kept per fixed stripe, not per thread.
    EXPECT_EQ(deviation(Statistic::theo1, phase, m, {.threads = 1, .reach = Reach::extended}).deviation,
              deviation(Statistic::theo1, phase, m, {.threads = 3, .reach = Reach::extended}).deviation);
  }  // Factors in any order, repeated, up to m = N (one value of i).
  const auto y = white_plus_random_walk(2000, 9);
  const auto phase = centred_phase(y, 1.0);
  std::vector<std::size_t> m = {2000, 2, 1998};
  for (std::size_t k = 1000; k >= 4; k -= 2) m.push_back(k);
  m.push_back(2);
  m.push_back(1000);
  const DeviationOptions wide{.reach = Reach::extended};
  const auto grid = deviation(Statistic::theo1, phase, m, wide);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::size_t one[] = {m[i]};
    EXPECT_LT(std::abs(grid.deviation[i] / deviation(Statistic::theo1, phase, one, wide).deviation[0] - 1), 1e-13)
        << m[i];
  }
}

TEST(TotalFamilyDirect, MtotdevAndHtotdevOfManyFactorsFromLagProductsEqualTheDirectSums) {
  // A grid such as --taus all takes mtotdev's, ttotdev's and htotdev's sums
  // from lag products (subsequence_lag_sums.hpp), whose terms cancel by up
  // to the square of a subsequence's trend over its residual (large on
  // random-walk FM, and on a drift): against the direct sums of one factor
  // at a time (odd and even 3m; one subsequence at the last m: mtotdev on
  // 2 000 samples, htotdev on 2 001), and against eq. (27) itself.
  std::mt19937_64 gen(23);
  std::normal_distribution<double> g;
  std::vector<double> walk(2001);
  double w = 0;
  for (std::size_t i = 0; i < walk.size(); ++i) walk[i] = 100.0 + 1e-3 * i + (w += g(gen));  // RWFM, offset, drift
  for (const auto& y : {white_plus_random_walk(2000, 4), walk}) {
    const auto phase = centred_phase(y, 1.0);
    for (Statistic s : {Statistic::mtotdev, Statistic::ttotdev, Statistic::htotdev}) {
      SCOPED_TRACE(std::string(name(s)) + ", N = " + std::to_string(y.size()));
      std::vector<std::size_t> m;
      for (std::size_t k = 1; k <= max_averaging_factor(s, y.size()); ++k) m.push_back(k);
      ASSERT_TRUE(detail::subsequence_lag_sums_pay(s == Statistic::htotdev ? y.size() : y.size() + 1, m));
      const auto grid = deviation(s, phase, m);
      double worst = 0;
      for (std::size_t i = 0; i < m.size(); ++i) {
        const std::size_t one[] = {m[i]};
        worst = std::max(worst, std::abs(grid.deviation[i] / deviation(s, phase, one).deviation[0] - 1));
      }
      // The direct sums' own rounding: 1.7e-13 at m = 1 on the drift.
      EXPECT_LT(worst, 1e-12);
      for (std::size_t k : {1, 2, 7, 33, 666, 667}) {
        if ((s == Statistic::htotdev && k == 1) || k > m.size()) continue;  // htotdev: the overlapping HDEV at m = 1
        SCOPED_TRACE("m = " + std::to_string(k));
        ld direct = s == Statistic::htotdev ? direct_htotdev(y, k) : direct_mtotdev(y, k);
        if (s == Statistic::ttotdev) direct *= static_cast<ld>(k) / std::sqrt(3.0L);
        EXPECT_LT(std::abs(grid.deviation[k - 1] / static_cast<double>(direct) - 1), 1e-13);
      }
      // The lags' partial sums are kept per fixed stripe, not per thread.
      EXPECT_EQ(deviation(s, phase, m, {.threads = 1}).deviation, deviation(s, phase, m, {.threads = 3}).deviation);
    }
  }
}

TEST(TotalFamilyDirect, ThreadCountDoesNotChangeABit) {
  const auto y = white_plus_random_walk(5000, 3);
  const auto phase = centred_phase(y, 1.0);
  const std::vector<std::size_t> m = {1, 7, 64, 500};
  for (Statistic s : {Statistic::totdev, Statistic::mtotdev, Statistic::htotdev}) {
    EXPECT_EQ(deviation(s, phase, m, {.threads = 1}).deviation, deviation(s, phase, m, {.threads = 3}).deviation);
  }
  const std::vector<std::size_t> even = {10, 64, 500};
  EXPECT_EQ(deviation(Statistic::theo1, phase, even, {.threads = 1}).deviation,
            deviation(Statistic::theo1, phase, even, {.threads = 3}).deviation);
}

TEST(TotalEdf, FormulasAtChosenPoints) {
  // totdev WFM 1.5·N/m, FFM 1.17·N/m − 0.22 (SP 1065 §5.2.11).
  // T/τ = 1001/m for 1000 rate samples.
  EXPECT_DOUBLE_EQ(total_edf(Statistic::totdev, 0, 10, 1000), 1.5 * 100.1);
  EXPECT_DOUBLE_EQ(total_edf(Statistic::totdev, -1, 10, 1000), 1.17 * 100.1 - 0.22);
  // mtotdev m ≥ 10: 1.10·T/τ − 1.20 (WFM); m < 10 the MVAR edf.
  EXPECT_DOUBLE_EQ(total_edf(Statistic::mtotdev, 0, 10, 1000), 1.1 * 100.1 - 1.2);
  EXPECT_DOUBLE_EQ(total_edf(Statistic::ttotdev, 0, 4, 1000), equivalent_dof(Statistic::mdev, 0, 4, 1001));
  // htotdev m ≥ 10: (T/τ)/(0.546 + 1.41·τ/T).
  EXPECT_DOUBLE_EQ(total_edf(Statistic::htotdev, 0, 16, 1000), 62.5625 / (0.546 + 1.41 / 62.5625));
  // The totvar bias at RWFM, m = N/4: √(1 − 0.75/4·1000/1001).
  EXPECT_DOUBLE_EQ(totdev_bias_factor(-2, 250, 1000), std::sqrt(1 - 0.75 * 250 / 1001.0));
  EXPECT_DOUBLE_EQ(totdev_bias_factor(0, 250, 1000), 1.0);
  // Thêo1 (SP 1065 §5.2.15) at m = 100: r = 75, N = 1001 phase points.
  const double n = 1001, r = 75;
  EXPECT_DOUBLE_EQ(total_edf(Statistic::theo1, 2, 100, 1000), 0.86 * (n + 1) * (n - 100) / (n - r) * (r / (r + 1.14)));
  EXPECT_DOUBLE_EQ(total_edf(Statistic::theo1, 0, 100, 1000),
                   ((4.1 * n + 0.8) / r - (3.1 * n + 6.5) / n) * (std::pow(r, 1.5) / (std::pow(r, 1.5) + 5.2)));
  EXPECT_DOUBLE_EQ(total_edf(Statistic::theo1, -3, 100, 1000), total_edf(Statistic::theo1, -2, 100, 1000));
  EXPECT_THROW(total_edf(Statistic::oadev, 0, 10, 1000), resotherm::RequestError);
}

// The Thêo1 edf is what a χ² with that many degrees of freedom would have:
// 2·E[σ²]²/Var[σ²] over 400 seeded records of 1000 samples of each power
// law (Kasdin's generator), against the formula at m = 20 and 100: within
// 15 % (observed 0.92–1.07; the simulation's own error is about 7 %). With
// r = m in place of 0.75·m white FM at m = 100 would be 25 % off, random-walk
// FM 50 %.
TEST(TotalEdf, Theo1EdfMatchesTheSpreadOfSimulatedRecords) {
  std::mt19937_64 rng(1065);
  constexpr int trials = 400;
  const std::vector<std::size_t> m = {20, 100};
  for (int alpha : {2, 1, 0, -1, -2}) {
    std::vector<double> sum(m.size()), sum2(m.size());
    for (int t = 0; t < trials; ++t) {
      const auto y = test::kasdin_noise(1000, alpha, 1.0, rng);
      const auto r = deviation(Statistic::theo1, centred_phase(y, 1.0), m, {.threads = 1});
      for (std::size_t i = 0; i < m.size(); ++i) {
        const double v = r.deviation[i] * r.deviation[i];
        sum[i] += v;
        sum2[i] += v * v;
      }
    }
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double mean = sum[i] / trials, var = sum2[i] / trials - mean * mean;
      const double simulated = 2 * mean * mean / var, formula = total_edf(Statistic::theo1, alpha, m[i], 1000);
      EXPECT_NEAR(simulated / formula, 1.0, 0.15) << "alpha " << alpha << ", m = " << m[i];
    }
  }
}

}  // namespace
}  // namespace resotherm::analysis
