// Google Benchmark: whole-log calibration of a ramp log (a 10^7-row ramp log
// should calibrate in seconds). The log is ramp-chamber's gyro (8 + 25 min
// lags, dT/dt term) at 10 Hz over 10^6 s: 10^7 rows, generated once by the
// simulator. Measured: calibrate_series (auto: plateau detection, then the
// lag fit and the binned fit), and its parts.
#include <benchmark/benchmark.h>

#include "resotherm/calib/series_calibration.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/sim_table.hpp"

namespace {

using namespace resotherm;

const sim::SimTable& ramp_log(std::size_t rows) {
  static std::size_t made = 0;
  static sim::SimTable t;
  if (made != rows) {
    sim::Scenario s = *sim::find_scenario("ramp-chamber");
    s.rate_hz = 10.0;
    // The 6 h ramp schedule repeated to fill the log.
    std::vector<sim::ProfilePoint> p;
    const double span = static_cast<double>(rows - 1) / s.rate_hz;
    const double base[] = {-10, 50, -10, 50};
    const double dt[] = {7200, 3600, 3600, 7200};
    double time = 0;
    p.push_back({0, -10});
    for (int k = 0; time < span; k = (k + 1) % 4) {
      time += dt[k];
      p.push_back({time, base[(k + 1) % 4]});
    }
    s = sim::with_profile(s, sim::ChamberProfile(std::move(p)), "bench");
    s.duration_s = span;
    t = sim::simulate_table(s, 1);
    made = rows;
  }
  return t;
}

calib::SeriesInput input(const sim::SimTable& t) {
  return {t.column("time_s"), t.column("chamber_temp_c"), {}, t.column("freq_hz"), t.column("rate_dph"), {}};
}

void BM_CalibrateSeries(benchmark::State& state) {
  const auto& t = ramp_log(static_cast<std::size_t>(state.range(0)));
  const calib::SeriesInput in = input(t);
  for (auto _ : state) {
    calib::AxisCalibration c = calib::calibrate_series(in);
    if (!c.ok()) state.SkipWithError(c.message.c_str());
    benchmark::DoNotOptimize(c.bias.coefficients.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CalibrateSeries)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CalibrateSeriesRampForced(benchmark::State& state) {
  const auto& t = ramp_log(static_cast<std::size_t>(state.range(0)));
  calib::SeriesOptions o;
  o.method = calib::Method::ramp;
  const calib::SeriesInput in = input(t);
  for (auto _ : state) benchmark::DoNotOptimize(calib::calibrate_series(in, o).bias.order);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CalibrateSeriesRampForced)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ThermalLagFit(benchmark::State& state) {
  const auto& t = ramp_log(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        calib::fit_thermal_lag(t.column("time_s"), t.column("chamber_temp_c"), t.column("freq_hz")).k_hz_per_c);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ThermalLagFit)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
