// The deviations' exactness at scale, measured: 10^8 white-noise rates with a mean
// 100× the noise. OADEV at several τ from resotherm's centred running sums
// against an independent long-double direct sum over the rates themselves
// (a sliding window of first differences, NIST SP 1065 eq. (7), no running
// sums), reported as the worst relative difference; MDEV and HDEV against
// the same record with the mean subtracted exactly (y − 100 is exact for
// y in [50, 200]). One iteration: ~2.5 GB and a few seconds.
// Run: build/bench/bench_exactness
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"

namespace {

using namespace resotherm::analysis;

// σ²_y(mτ0) (overlapping, eq. (7)) from the rates y in long double:
// the window Σ_{i<m} (y[k+m+i] − y[k+i]) slides by one sample per term.
long double direct_oavar(const std::vector<double>& y, std::size_t m) {
  const std::size_t terms = y.size() + 1 - 2 * m;
  long double w = 0.0L, sum = 0.0L;
  for (std::size_t i = 0; i < m; ++i) w += static_cast<long double>(y[m + i]) - y[i];
  for (std::size_t k = 0;; ++k) {
    sum += w * w;
    if (k + 1 == terms) break;
    w += (static_cast<long double>(y[k + 2 * m]) - y[k + m]) - (static_cast<long double>(y[k + m]) - y[k]);
  }
  const long double mm = static_cast<long double>(m);
  return sum / (2.0L * mm * mm * static_cast<long double>(terms));
}

void ExactnessAtScale(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937_64 rng(2017);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = 100.0 + g(rng);
    z[i] = y[i] - 100.0;  // exact (Sterbenz)
  }
  const std::vector<std::size_t> m_direct = {1, 2, 1024, std::size_t{1} << 20, n / 8};
  double oadev_worst = 0, mdev_worst = 0, hdev_worst = 0;
  for (auto _ : state) {
    const CentredPhase py = centred_phase(y, 1.0);
    const auto r = deviation(Statistic::oadev, py, m_direct);
    for (std::size_t i = 0; i < m_direct.size(); ++i) {
      const double want = static_cast<double>(std::sqrt(direct_oavar(y, m_direct[i])));
      oadev_worst = std::max(oadev_worst, std::abs(r.deviation[i] / want - 1));
    }
    const CentredPhase pz = centred_phase(z, 1.0);
    for (Statistic stat : {Statistic::mdev, Statistic::ohdev}) {
      const auto m = averaging_factors({}, stat, n, 1.0);
      const auto a = deviation(stat, py, m), b = deviation(stat, pz, m);
      double& worst = stat == Statistic::mdev ? mdev_worst : hdev_worst;
      for (std::size_t i = 0; i < m.size(); ++i) worst = std::max(worst, std::abs(a.deviation[i] / b.deviation[i] - 1));
    }
  }
  state.counters["oadev_vs_direct"] = oadev_worst;
  state.counters["mdev_vs_mean_free"] = mdev_worst;
  state.counters["ohdev_vs_mean_free"] = hdev_worst;
}
BENCHMARK(ExactnessAtScale)->Arg(100000000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
