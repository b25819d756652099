// Reading numbers (Google Benchmark): one shortest-round-trip rate cell by
// std::from_chars, and scan_columns on a 10^6-row
// two-column CSV (time_s,rate_dph as bench/make_adev_csv.py writes them),
// with the rate only, both columns, and the time column as a step summary.
// Run: build/bench/bench_io (writes /tmp/resotherm-bench-io.csv)
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "resotherm/io/column_scan.hpp"

namespace {

std::vector<std::string> rate_cells(std::size_t n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(3.0, 0.5);
  std::vector<std::string> cells;
  for (std::size_t i = 0; i < n; ++i) {
    char buf[32];
    *std::to_chars(buf, buf + sizeof buf, g(rng)).ptr = 0;
    cells.emplace_back(buf);
  }
  return cells;
}

void FromChars(benchmark::State& state) {
  const auto cells = rate_cells(4096);
  for (auto _ : state)
    for (const auto& c : cells) {
      double v = 0;
      std::from_chars(c.data(), c.data() + c.size(), v);
      benchmark::DoNotOptimize(v);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(cells.size()));
}
BENCHMARK(FromChars);

const std::string& csv_path() {
  static const std::string path = [] {
    const std::string p = "/tmp/resotherm-bench-io.csv";
    if (std::ifstream(p).good()) return p;  // written by an earlier run
    std::ofstream f(p);
    f << "time_s,rate_dph\n";
    const auto cells = rate_cells(1000000);
    char t[32];
    for (std::size_t i = 0; i < cells.size(); ++i) {
      std::snprintf(t, sizeof t, "%.2f", static_cast<double>(i) / 100.0);
      f << t << ',' << cells[i] << '\n';
    }
    return p;
  }();
  return path;
}

void ScanRateColumn(benchmark::State& state) {
  csv_path();  // written once, outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(resotherm::io::scan_columns(csv_path(), {"rate_dph"}).rows());
  state.SetItemsProcessed(state.iterations() * 1000000);
}
BENCHMARK(ScanRateColumn)->Unit(benchmark::kMillisecond)->UseRealTime();

void ScanTimeAndRate(benchmark::State& state) {
  csv_path();
  for (auto _ : state) benchmark::DoNotOptimize(resotherm::io::scan_columns(csv_path(), {"time_s", "rate_dph"}).rows());
  state.SetItemsProcessed(state.iterations() * 1000000);
}
BENCHMARK(ScanTimeAndRate)->Unit(benchmark::kMillisecond)->UseRealTime();

void ScanRateWithTimeSummarised(benchmark::State& state) {
  csv_path();
  const resotherm::io::ColumnScanOptions options{.summarise = {"time_s"}};
  for (auto _ : state)
    benchmark::DoNotOptimize(resotherm::io::scan_columns(csv_path(), {"time_s", "rate_dph"}, options).rows());
  state.SetItemsProcessed(state.iterations() * 1000000);
}
BENCHMARK(ScanRateWithTimeSummarised)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
