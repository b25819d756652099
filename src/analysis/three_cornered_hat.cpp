#include "resotherm/analysis/three_cornered_hat.hpp"

#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <string>

#include "resotherm/error.hpp"

namespace resotherm::analysis {

std::array<double, 3> hat_variances(double ab, double bc, double ca) noexcept {
  return {0.5 * (ab + ca - bc), 0.5 * (ab + bc - ca), 0.5 * (bc + ca - ab)};
}

ThreeCorneredHat three_cornered_hat(std::span<const double> ab, std::span<const double> bc,
                                    std::span<const double> ca, double tau0_s, const TauSpec& taus,
                                    Statistic stat) {
  if (ab.size() != bc.size() || ab.size() != ca.size())
    throw DataError(fmt::format("three-cornered hat: the three records differ in length ({}, {}, {})", ab.size(),
                                bc.size(), ca.size()));
  if (is_time_interval_error(stat))
    throw RequestError(fmt::format("three-cornered hat: {} is not a variance", name(stat)));
  ThreeCorneredHat h;
  const std::vector<std::size_t> m = averaging_factors(taus, stat, ab.size(), tau0_s);
  const std::span<const double> rec[3] = {ab, bc, ca};
  for (int k = 0; k < 3; ++k) h.pairs[k] = deviation(stat, centred_phase(rec[k], tau0_s), m);
  h.m = m;
  h.tau_s = h.pairs[0].tau_s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto sq = [&](int k) { return h.pairs[k].deviation[i] * h.pairs[k].deviation[i]; };
    const auto v = hat_variances(sq(0), sq(1), sq(2));
    for (int u = 0; u < 3; ++u) {
      h.variance[u].push_back(v[u]);
      h.deviation[u].push_back(v[u] >= 0 ? std::sqrt(v[u]) : nan);
    }
  }
  return h;
}

}  // namespace resotherm::analysis
