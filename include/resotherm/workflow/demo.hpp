#pragma once
// What `resotherm demo` computes: the seed paper's experiment end to end on
// the simulator (docs/physics.md, docs/simulator.md), plus the paper's open claim measured, the
// resonator against a case sensor as the thermometer.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace resotherm::workflow {

struct DemoArgs {
  std::string out_dir = "demo-out";  // summary.json, model.json and the CSVs
  std::uint64_t seed = 1;            // each scenario uses seed + its index
  double tau_s = 10.0;               // bias stability window (GJB: 10 s)
  int bias_order = 2;                // the paper's quadratic, eq. (15)
};

// Drift (1σ of τ-averages) of one run compensated three ways.
struct ThreeWay {
  std::string scenario;
  double uncompensated = 0.0;
  double sensorless = 0.0;   // from the frequency, T̂ = (f − f0)/k (the paper's method)
  double case_sensor = 0.0;  // from the case sensor's reading
  double ideal = 0.0;        // from the true resonator temperature (truth column)
};

struct DemoResult {
  std::string summary_json;       // what summary.json holds
  std::string table;              // the readable table against the paper
};

// Runs the demo, writes DIR/summary.json, DIR/model.json and the CSVs.
DemoResult run_demo(const DemoArgs& args);

}  // namespace resotherm::workflow
