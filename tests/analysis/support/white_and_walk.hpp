#pragma once
// Test support: n rates of white FM (unit variance) plus a random walk of
// step 0.05, seeded, around `mean`: several noise slopes on one record.
#include <cstddef>
#include <random>
#include <vector>

namespace resotherm::test {

inline std::vector<double> white_and_walk(std::size_t n, unsigned seed, double mean) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> y(n);
  double walk = 0;
  for (auto& v : y) {
    walk += 0.05 * g(rng);
    v = mean + g(rng) + walk;
  }
  return y;
}

}  // namespace resotherm::test
