// Fleet statistics: median, 1.4826·MAD, extremes and out-of-family units on
// lots whose answers are known by hand.
#include <gtest/gtest.h>

#include "resotherm/db/fleet_json.hpp"
#include "resotherm/db/fleet_statistics.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/limits_file.hpp"
#include "resotherm/io/model_json.hpp"
#include "support/cli.hpp"

namespace resotherm::db {
namespace {

CalibrationRecord unit(const std::string& id, double k, double f0, std::vector<double> c) {
  model::GyroModel m;
  m.axes.resize(1);
  m.axis().thermometer.k_hz_per_c = k;
  m.axis().thermometer.f0_hz = f0;
  m.axis().thermometer.residual_sd_hz = 1e-4;
  m.axis().bias.coefficients = std::move(c);
  m.axis().bias.residual_sd = 0.5;
  m.units.rate = {resotherm::core::RateUnit::deg_per_h, {}};
  CalibrationRecord r;
  r.unit_id = id;
  r.version = 1;
  r.model_json = io::model_to_json(m);
  return r;
}

TEST(FleetStatistics, MedianAndMadByHand) {
  EXPECT_DOUBLE_EQ(median_of({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median_of({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(median_of({})));
  // |x − 3| = 2, 1, 0, 1, 97 → MAD 1.
  EXPECT_DOUBLE_EQ(robust_sd_of({1, 2, 3, 4, 100}), 1.4826);
}

TEST(FleetStatistics, FlagsTheUnitOutOfFamilyOnly) {
  std::vector<CalibrationRecord> lot;
  // k = 0.0530, 0.0531, ... 0.0539 (median 0.05345, MAD 0.00025), f0 alike.
  for (int i = 0; i < 10; ++i)
    lot.push_back(unit("U" + std::to_string(i), 0.0530 + 1e-4 * i, 3837.0 + 0.1 * i, {1400.0 + i, -37.0, -0.25}));
  lot.push_back(unit("BAD", 0.0600, 3837.5, {1404.0, -37.0, -0.25}));
  CalibrationRecord failed;
  failed.unit_id = "DEAD";
  failed.status = status_failed;
  failed.error = "no plateaus";
  lot.push_back(failed);
  const FleetStatistics s = fleet_statistics(lot);
  EXPECT_EQ(s.units, 12u);
  EXPECT_EQ(s.calibrated, 11u);
  EXPECT_EQ(s.failed, 1u);
  ASSERT_FALSE(s.quantities.empty());
  const Distribution& k = s.quantities[0];
  EXPECT_EQ(k.quantity, "k_hz_per_c");
  EXPECT_EQ(k.count, 11u);
  EXPECT_NEAR(k.median, 0.0535, 1e-12);   // 11 values: 0.0530..0.0539 and 0.0600
  EXPECT_NEAR(k.robust_sd, 1.4826 * 3e-4, 1e-12);  // |dev| sorted: 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 65 (×1e-4)
  EXPECT_DOUBLE_EQ(k.max, 0.0600);
  EXPECT_EQ(k.max_unit_id, "BAD");
  EXPECT_EQ(k.min_unit_id, "U0");
  ASSERT_EQ(s.outlier_units(), std::vector<std::string>{"BAD"});
  EXPECT_EQ(s.outliers[0].quantity, "k_hz_per_c");
  EXPECT_NEAR(s.outliers[0].robust_z, (0.0600 - 0.0535) / (1.4826 * 3e-4), 1e-9);
  EXPECT_NE(s.outliers[0].reason.find("robust z"), std::string::npos);
  // Bias c1, c2 are identical across the lot: MAD 0, no z, no flags.
  for (const auto& d : s.quantities)
    if (d.quantity == "bias_c1") {
      EXPECT_EQ(d.robust_sd, 0.0);
    }
  const auto j = stats_json(s, {});
  EXPECT_EQ(j["outliers"].size(), 1u);
  EXPECT_EQ(j["outliers"][0]["unit_id"], "BAD");
}

TEST(FleetStatistics, LimitsFlagWhatIsInFamilyButOutOfSpec) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "limits.json", R"({"bias_c0": {"max": 1405.5}, "k_hz_per_c": {"min": 0.0500}})");
  FleetOptions o;
  o.limits = io::read_limits((dir / "limits.json").string());
  ASSERT_EQ(o.limits.size(), 2u);
  std::vector<CalibrationRecord> lot;
  for (int i = 0; i < 10; ++i)
    lot.push_back(unit("U" + std::to_string(i), 0.0530 + 1e-4 * i, 3837.0 + 0.1 * i, {1400.0 + i, -37.0, -0.25}));
  const FleetStatistics s = fleet_statistics(lot, o);
  // c0 = 1406..1409 exceed 1405.5 (robust z at most (1409 − 1404.5)/(1.4826·2.5) = 1.2: limits only).
  EXPECT_EQ(s.outlier_units(), (std::vector<std::string>{"U6", "U7", "U8", "U9"}));
  for (const auto& x : s.outliers) EXPECT_NE(x.reason.find("outside the limits"), std::string::npos);

  test::write_file(dir / "bad.json", R"({"k_hz_per_c": {"lower": 1}})");
  EXPECT_THROW(io::read_limits((dir / "bad.json").string()), io::DataError);
  test::write_file(dir / "bad2.json", "[1, 2]");
  EXPECT_THROW(io::read_limits((dir / "bad2.json").string()), io::DataError);
  // The report's checks hold for the fleet too: min above max, a bound that is not finite.
  test::write_file(dir / "bad3.json", R"({"k_hz_per_c": {"min": 0.06, "max": 0.05}})");
  EXPECT_THROW(io::read_limits((dir / "bad3.json").string()), io::DataError);
  test::write_file(dir / "bad4.json", R"({"k_hz_per_c": {}})");
  EXPECT_THROW(io::read_limits((dir / "bad4.json").string()), io::DataError);
}

}  // namespace
}  // namespace resotherm::db
