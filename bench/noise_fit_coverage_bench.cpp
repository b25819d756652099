// Coverage of the noise model fit's intervals (noise_model_fit.hpp) on
// simulated records of white rate noise N plus rate random walk K: per seed
// one record, the fit, and whether the 95 % interval of N and of K holds the
// truth; the table in docs/noise-parameters.md comes from this program.
//   bench_noise_fit_coverage [seeds=50] [hours=3] [rate_hz=100]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/noise_model_fit.hpp"
#include "resotherm/sim/random_source.hpp"

int main(int argc, char** argv) {
  using namespace resotherm;
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 50;
  const double hours = argc > 2 ? std::atof(argv[2]) : 3.0;
  const double rate_hz = argc > 3 ? std::atof(argv[3]) : 100.0;
  const double tau0 = 1 / rate_hz;
  const auto n = static_cast<std::size_t>(hours * 3600 * rate_hz);
  // rad/s/√Hz and rad/s²/√Hz: a consumer MEMS gyro (crossover √3·N/K ≈ 17 s).
  const double n_true = 1e-4, k_true = 1e-5;
  int n_cover = 0, k_cover = 0, n_within = 0, k_within = 0;
  double n_err_max = 0, k_err_max = 0;
  std::vector<double> y(n);
  for (int seed = 1; seed <= seeds; ++seed) {
    sim::RandomSource rng(static_cast<std::uint64_t>(seed));
    double walk = 0;
    for (std::size_t i = 0; i < n; ++i) {
      walk += k_true * std::sqrt(tau0) * rng.normal();
      y[i] = n_true / std::sqrt(tau0) * rng.normal() + walk;
    }
    const auto curve = analysis::deviation(analysis::Statistic::oadev, y, tau0);
    const auto fit = analysis::fit_noise_model(curve, n);
    const auto& fn = fit[analysis::NoiseTerm::angle_random_walk];
    const auto& fk = fit[analysis::NoiseTerm::rate_random_walk];
    const double en = fn.value / n_true - 1, ek = fk.value / k_true - 1;
    n_cover += fn.low <= n_true && n_true <= fn.high;
    k_cover += fk.low <= k_true && k_true <= fk.high;
    n_within += std::abs(en) <= 0.03;
    k_within += std::abs(ek) <= 0.25;
    n_err_max = std::max(n_err_max, std::abs(en));
    k_err_max = std::max(k_err_max, std::abs(ek));
    std::printf("seed %3d  N %.5e [%.5e, %.5e] (%+.2f %%)  K %.4e [%.4e, %.4e] (%+.1f %%)  terms", seed,
               fn.value, fn.low, fn.high, 100 * en, fk.value, fk.low, fk.high, 100 * ek);
    for (auto t : analysis::noise_terms)
      if (fit[t].fitted) std::printf(" %s", std::string(analysis::symbol(t)).c_str());
    std::printf("  chi2 %.1f/%zu  passes %d\n", fit.chi2, fit.dof, fit.iterations);
  }
  std::printf("\n%d seeds, %g h at %g Hz, N = %g rad/s/sqrt(Hz), K = %g rad/s^2/sqrt(Hz)\n", seeds, hours, rate_hz,
              n_true, k_true);
  std::printf("N: within 3 %%: %d/%d, 95 %% interval covers %d/%d, largest error %.2f %%\n", n_within, seeds, n_cover,
              seeds, 100 * n_err_max);
  std::printf("K: within 25 %%: %d/%d, 95 %% interval covers %d/%d, largest error %.1f %%\n", k_within, seeds, k_cover,
              seeds, 100 * k_err_max);
  return 0;
}
