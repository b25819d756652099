#include "resotherm/firmware/reference_paths.hpp"

#include <gtest/gtest.h>

#include "firmware_test_support.hpp"
#include "resotherm/core/compensator.hpp"

namespace {

using namespace fwtest;

resotherm::core::Compensator<double> core_of(const ExportModel& m) {
  resotherm::core::CompensationModel<double> c;
  c.thermometer.k_hz_per_c = m.k_hz_per_c;
  c.thermometer.f0_hz = m.f0_hz;
  c.bias.count = m.bias_coefficients.size();
  for (std::size_t i = 0; i < c.bias.count; ++i) c.bias.coefficients[i] = m.bias_coefficients[i];
  c.freq_min_hz = m.range_min;
  c.freq_max_hz = m.range_max;
  return resotherm::core::Compensator<double>(c);
}

// The double path is core::Compensator's, bit for bit, across and beyond the range.
TEST(DoublePath, EqualsTheCoreBitForBit) {
  for (const ExportModel& m : {paper_gyro(), five_khz_negative_k()}) {
    auto core = core_of(m);
    const Cases c = make_cases(m, make_float_program(m), 20000, 7);
    for (std::size_t i = 0; i < c.in64.size(); ++i) {
      const auto s = core(c.in64[i], c.rate[i]);
      ASSERT_EQ(compensate_f64(m, c.in64[i], c.rate[i]), s.rate) << "f = " << c.in64[i];
      ASSERT_EQ(in_range_f64(m, c.in64[i]), s.in_range);
    }
  }
}

TEST(DoublePath, ExactReferenceAgreesWithDouble) {
  const ExportModel m = five_khz_negative_k();
  for (double f = m.range_min; f <= m.range_max; f += 0.37) {
    const double d = compensate_f64(m, f, 0.0);
    EXPECT_NEAR(static_cast<double>(compensate_exact(m, f, 0.0L)), d, 1e-12 * std::fabs(d) + 1e-12);
  }
}

}  // namespace
