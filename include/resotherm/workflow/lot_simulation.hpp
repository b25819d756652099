#pragma once
// A simulated production lot: N unit logs of one scenario, each
// gyro drawn with unit-to-unit spread (sim/unit_spread.hpp) and its own
// noise seed, plus the truth of every unit in DIR/lot_truth.json.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "resotherm/sim/scenario.hpp"
#include "resotherm/sim/unit_spread.hpp"

namespace resotherm::workflow {

struct LotRequest {
  sim::Scenario scenario;              // the base gyro and chamber profile
  std::size_t units = 30;
  std::uint64_t seed = 1;              // the lot's seed: unit i is the same gyro for any lot size
  sim::LotSpread spread{};
  std::vector<std::size_t> outliers;   // 1-based unit numbers planted out of family
  double outlier_k_factor = 1.10;      // their k is the drawn k times this
  std::string prefix = "U";            // unit ids U001, U002, ...
  std::string out_dir;
};

struct LotUnitTruth {
  std::string unit_id;
  std::string file;                    // the log, inside out_dir
  double k_hz_per_c = 0.0, f0_hz = 0.0;
  std::array<double, 3> bias_coefficients_dph{};
  std::uint64_t seed = 0;              // the simulator seed of its noise
  bool planted = false;
};

// The truths the request gives (nothing written).
std::vector<LotUnitTruth> lot_truth(const LotRequest& request);
// Writes out_dir/<unit_id>.csv per unit and out_dir/lot_truth.json; returns the truths.
std::vector<LotUnitTruth> write_lot(const LotRequest& request);

}  // namespace resotherm::workflow
