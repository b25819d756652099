#pragma once
// Unit-to-unit spread of a production lot: each unit's measured
// thermometer (k, f0; seed paper eq. 18) and bias coefficients (eq. 19)
// drawn around a base gyro, seeded per unit so that unit i is the same gyro
// whatever the lot size. Assumed spreads (not from the paper): 1.5 % in k,
// 0.5 Hz in f0, and a few per cent of each bias coefficient.
#include <array>
#include <cstddef>
#include <cstdint>

#include "resotherm/sim/scenario.hpp"

namespace resotherm::sim {

struct LotSpread {
  double k_relative_sd = 0.015;                             // 1σ of k/k_base − 1
  double f0_sd_hz = 0.5;                                    // 1σ of f0, Hz
  std::array<double, 3> bias_sd_dph{30.0, 1.0, 0.01};       // 1σ of c0 (°/h), c1 (°/h/°C), c2 (°/h/°C²)
};

// Unit `index` of the lot `lot_seed`: the base gyro with k·(1 + k_relative_sd·z),
// f0 + f0_sd_hz·z and cᵢ + bias_sd_dph[i]·z, z standard normals from an
// independent stream per unit (RandomSource::stream(lot_seed, index)).
GyroParameters lot_unit(const GyroParameters& base, const LotSpread& spread, std::uint64_t lot_seed,
                        std::size_t index);

// The simulator seed of unit `index` (its noise), distinct per unit.
std::uint64_t lot_unit_seed(std::uint64_t lot_seed, std::size_t index) noexcept;

}  // namespace resotherm::sim
