// The resonator's physics against the seed paper's equations.
#include "resotherm/sim/resonator_physics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "resotherm/sim/gyro_simulator.hpp"

namespace {

using namespace resotherm::sim;

// Eq. (1) with eqs. (2)–(5) written out independently of the code under test:
// f ∝ (d/R²)·√(E/(ρ(1 − μ²))), R and μ constant.
double eq1_frequency(double f_ref, double alpha, double beta_e, double t) {
  const double d = 1.0 + alpha * t;            // eq. (3)
  const double e = 1.0 + beta_e * t;           // eq. (2)
  const double rho = 1.0 / (1.0 + 3.0 * alpha * t);  // eq. (5)
  return f_ref * d * std::sqrt(e / rho);
}

TEST(ResonatorPhysics, FrequencyIsEquationSixFromEquationsOneToFive) {
  const ResonatorPhysics r{3837.0, 6.2e-6, 0.3e-6};
  for (double t = -40.0; t <= 80.0; t += 7.5)
    EXPECT_NEAR(r.frequency_hz(t), eq1_frequency(3837.0, 6.2e-6, 0.3e-6, t), 1e-9) << "T = " << t;
}

TEST(ResonatorPhysics, PaperMaterialGivesTheEquationSevenSlope) {
  // Eq. (7): β_f = 5/2·α + 1/2·βE = 15.65e-6/°C with the paper's α and βE
  // (the paper prints 15.5e-6); at 3837 Hz that is 0.0600 Hz/°C, not the
  // measured 0.0536 Hz/°C (docs/physics.md).
  const ResonatorPhysics r{3837.0, 6.2e-6, 0.3e-6};
  EXPECT_NEAR(r.slope_hz_per_c() / 3837.0, 15.65e-6, 1e-12);
  // The curvature of eq. (6) is second order: over ±50 °C the line of
  // eq. (7) is off by less than f·(3α)²·T² ≈ 1e-3 Hz.
  for (double t = -50.0; t <= 50.0; t += 10.0)
    EXPECT_NEAR(r.frequency_hz(t), 3837.0 + r.slope_hz_per_c() * t, 1e-3);
}

TEST(ResonatorPhysics, EffectiveModulusCoefficientReproducesTheMeasuredSlope) {
  const double beta = effective_beta_e_per_c(0.0536, 3837.4714, 6.2e-6);
  const ResonatorPhysics r{3837.4714, 6.2e-6, beta};
  EXPECT_NEAR(r.slope_hz_per_c(), 0.0536, 1e-12);
  // Least-squares slope of eq. (6) over the paper's −10…50 °C points.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int t = -10; t <= 50; t += 10) {
    const double f = r.frequency_hz(t);
    sx += t, sy += f, sxx += t * t, sxy += t * f;
  }
  const double n = 7.0;
  // Eq. (6) is f_ref·(1 + s·T + c·T² + O(T³)) with s = 5/2·α + 1/2·βE and
  // c = s²/2 − α²/2 − βE²/4 − 9α²/4 (ln expansion); the fitted line's slope
  // over points symmetric about 20 °C is f_ref·(s + 2·c·20): 3e-5 below k.
  const double s = 2.5 * 6.2e-6 + 0.5 * beta;
  const double c = s * s / 2 - 6.2e-6 * 6.2e-6 / 2 - beta * beta / 4 - 9 * 6.2e-6 * 6.2e-6 / 4;
  EXPECT_NEAR((n * sxy - sx * sy) / (n * sxx - sx * sx), 3837.4714 * (s + 2 * c * 20), 1e-8);
}

TEST(BiasPhysics, FactorsOfThePapersQuadraticReproduceIt) {
  // Eq. (19) S = −0.25T² − 36.92T + 1469.5 in the eq. (12) form.
  const auto b = bias_physics_from_quadratic(1469.5, -36.92, -0.25);
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->gamma1_per_c + b->gamma2_per_c, -36.92 / 1469.5, 1e-15);
  EXPECT_NEAR(b->gamma1_per_c * b->gamma2_per_c, -0.25 / 1469.5, 1e-17);
  for (double t = -10.0; t <= 50.0; t += 5.0)
    EXPECT_NEAR(b->bias_dph(t), -0.25 * t * t - 36.92 * t + 1469.5, 1e-9);
}

TEST(BiasPhysics, AQuadraticWithoutRealFactorsIsNotOfTheEquationTwelveForm) {
  EXPECT_FALSE(bias_physics_from_quadratic(1.0, 0.0, 1.0).has_value());  // 1 + T²
  EXPECT_FALSE(bias_physics_from_quadratic(0.0, 1.0, 1.0).has_value());
}

TEST(GyroTruth, SoakedResonatorReproducesThePapersMeasuredCurves) {
  // At soak the resonator is self_heating_c above the chamber; measured
  // against the chamber, the gyro must show eq. (18) and eq. (19).
  GyroParameters g;
  const GyroTruth truth = derive_truth(g);
  const double dts = g.thermal.self_heating_c;
  ASSERT_GT(dts, 0.0);
  for (double tc = -10.0; tc <= 50.0; tc += 10.0) {
    // Exact at tc = 0; elsewhere off by eq. (6)'s curvature (≈ −4e-8 Hz/°C²)
    // about ΔTs: under 2e-4 Hz (4 mK) over the range, 1/50 of the paper's
    // 0.01 Hz fit residual.
    EXPECT_NEAR(truth.resonator.frequency_hz(tc + dts), g.f0_hz + g.k_hz_per_c * tc, 2e-4) << tc;
    EXPECT_NEAR(truth.bias.bias_dph(tc + dts), -0.25 * tc * tc - 36.92 * tc + 1469.5, 1e-9) << tc;
  }
}

}  // namespace
