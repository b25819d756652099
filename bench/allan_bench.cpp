// In-memory Allan deviations (Google Benchmark): octave OADEV on 10^6 and
// 10^7 samples (centring + running sums + all octave taus), and every τ at once
// (--taus all) on 10^6; the noise identification from the sums on 10^7.
// Run: build/bench/bench_allan
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/noise_identification.hpp"

namespace {

std::vector<double> record(std::size_t n) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> y(n);
  for (auto& v : y) v = 100.0 + g(rng);
  return y;
}

using namespace resotherm::analysis;

void OadevOctave(benchmark::State& state) {
  const auto y = record(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto r = deviation(Statistic::oadev, y, 1.0);
    benchmark::DoNotOptimize(r.deviation.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(OadevOctave)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void MdevOctave(benchmark::State& state) {
  const auto y = record(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto r = deviation(Statistic::mdev, y, 1.0);
    benchmark::DoNotOptimize(r.deviation.data());
  }
}
BENCHMARK(MdevOctave)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void OadevAllTaus(benchmark::State& state) {
  const auto y = record(static_cast<std::size_t>(state.range(0)));
  TauSpec all;
  all.grid = TauGrid::all;
  for (auto _ : state) {
    auto r = deviation(Statistic::oadev, y, 1.0, all);
    benchmark::DoNotOptimize(r.deviation.data());
  }
}
BENCHMARK(OadevAllTaus)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace



namespace {
void CentringOnly(benchmark::State& state) {
  const auto y = record(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto p = centred_phase(y, 1.0);
    benchmark::DoNotOptimize(p.sums.data());
  }
}
BENCHMARK(CentringOnly)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();

// What `resotherm adev` does: the record's own storage becomes the sums
// (the copy of the record is made outside the timing).
void CentringOnlyInPlace(benchmark::State& state) {
  const auto y = record(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<double> copy;
    copy.reserve(y.size() + 1);
    copy.assign(y.begin(), y.end());
    state.ResumeTiming();
    auto p = centred_phase(std::move(copy), 1.0);
    benchmark::DoNotOptimize(p.sums.data());
  }
}
BENCHMARK(CentringOnlyInPlace)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();

void OadevOctaveSumsOnly(benchmark::State& state) {
  const auto y = record(static_cast<std::size_t>(state.range(0)));
  const auto p = centred_phase(y, 1.0);
  const auto m = averaging_factors({}, Statistic::oadev, y.size(), 1.0);
  for (auto _ : state) {
    auto r = deviation(Statistic::oadev, p, m);
    benchmark::DoNotOptimize(r.deviation.data());
  }
}
BENCHMARK(OadevOctaveSumsOnly)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();

// What `resotherm adev` adds per octave τ: the noise type from the same
// sums (lag-1 ACF, one sweep split over the threads).
void NoiseIdOctaveFromSums(benchmark::State& state) {
  const auto y = record(static_cast<std::size_t>(state.range(0)));
  const auto p = centred_phase(y, 1.0);
  const auto m = averaging_factors({}, Statistic::oadev, y.size(), 1.0);
  for (auto _ : state) {
    auto e = identify_noise(p, m);
    benchmark::DoNotOptimize(e.data());
  }
}
BENCHMARK(NoiseIdOctaveFromSums)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace
BENCHMARK_MAIN();
