#include "resotherm/io/model_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "resotherm/io/data_error.hpp"
#include "support/cli.hpp"

namespace {

using resotherm::io::DataError;
using resotherm::io::read_model;
using resotherm::model::GyroModel;
using resotherm::model::ThermometerKind;
using resotherm::io::write_model;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

GyroModel paper() {
  GyroModel m;
  auto& a = m.axes.emplace_back();
  a.name = a.rate_col = "rate_dph";
  a.thermometer.k_hz_per_c = 0.0536;
  a.thermometer.f0_hz = 3837.47;
  a.bias.coefficients = {1469.5, -36.92, -0.25};
  a.range.freq_min_hz = 3836.93;
  a.range.freq_max_hz = 3840.15;
  m.units.rate = {resotherm::core::RateUnit::deg_per_h, {}};
  return m;
}

TEST(ModelJson, RoundTripsExactly) {
  auto p = (scratch_dir() / "model.json").string();
  write_model(p, paper());
  const GyroModel m = read_model(p);
  ASSERT_EQ(m.axes.size(), 1u);
  EXPECT_EQ(m.axis().thermometer.k_hz_per_c, 0.0536);
  EXPECT_EQ(m.axis().thermometer.f0_hz, 3837.47);
  EXPECT_EQ(m.axis().bias.coefficients, paper().axis().bias.coefficients);
  EXPECT_EQ(m.axis().range.freq_max_hz, 3840.15);
  EXPECT_TRUE(std::isnan(m.axis().bias.residual_sd));  // not given, not invented
  EXPECT_EQ(m.units.rate, (resotherm::model::RateUnitLabel{resotherm::core::RateUnit::deg_per_h, {}}));
  auto core = resotherm::io::to_core<float>(m.axis());
  EXPECT_EQ(core.bias.count, 3u);
}

TEST(ModelJson, KeepsDesignSectionFiveKeysAtTopLevel) {
  // Readers of the contract look for thermometer.k_hz_per_c and bias.coefficients at top level.
  const std::string text = resotherm::io::model_to_json(paper());
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
  const GyroModel top = resotherm::io::model_from_json(
      R"({"format":"resotherm-model","version":1,"thermometer":{"k_hz_per_c":0.0536,"f0_hz":3837.47},)"
      R"("bias":{"coefficients":[1469.5,-36.92,-0.25]}})",
      "v1.json");
  EXPECT_EQ(top.axis().bias.coefficients, paper().axis().bias.coefficients);
  EXPECT_FALSE(top.axis().range.recorded());  // no range: nothing counts as outside
}

TEST(ModelJson, RoundTripsEveryAxisKindAndTerm) {
  GyroModel m = paper();
  m.axes.reserve(3);  // the references below stay valid
  auto& sensor = m.axes.emplace_back();
  sensor.name = sensor.rate_col = sensor.sensor_col = "imu_temp_c";
  sensor.thermometer.kind = ThermometerKind::sensor;
  sensor.bias.coefficients = {0.1, 0.002};
  sensor.bias.covariance = {{1e-6, 0.0}, {0.0, 1e-9}};
  sensor.bias.rate_term = resotherm::model::RateTerm{-3.5, 120.0};
  sensor.scale_factor = resotherm::model::ScaleFactorModel{{12.0, -0.5, 0.01}, {}};
  auto& none = m.axes.emplace_back();
  none.name = "z_dph";
  none.thermometer.kind = ThermometerKind::none;
  none.thermometer.freq_ref_hz = 5000.25;
  none.bias.coefficients = {3.0};
  m.provenance.unit_id = "SN 0042 \xff";  // not UTF-8: carried through, not an abort
  m.provenance.input_sha256 = "ab";
  const GyroModel r = resotherm::io::model_from_json(resotherm::io::model_to_json(m), "m.json");
  ASSERT_EQ(r.axes.size(), 3u);
  EXPECT_EQ(r.axes[1].thermometer.kind, ThermometerKind::sensor);
  EXPECT_EQ(r.axes[1].sensor_col, "imu_temp_c");
  EXPECT_EQ(r.axes[1].bias.covariance, sensor.bias.covariance);
  ASSERT_TRUE(r.axes[1].bias.rate_term);
  EXPECT_EQ(r.axes[1].bias.rate_term->coefficient, -3.5);
  EXPECT_EQ(r.axes[1].bias.rate_term->filter_tau_s, 120.0);
  ASSERT_TRUE(r.axes[1].scale_factor);
  EXPECT_EQ(r.axes[1].scale_factor->coefficients_ppm, sensor.scale_factor->coefficients_ppm);
  EXPECT_EQ(r.axes[2].thermometer.kind, ThermometerKind::none);
  EXPECT_EQ(r.axes[2].thermometer.freq_ref_hz, 5000.25);
  EXPECT_EQ(r.provenance.input_sha256, "ab");
  EXPECT_EQ(r.provenance.unit_id.substr(0, 8), "SN 0042 ");
}

std::string error_of(const std::string& text) {
  auto p = scratch_dir() / "model.json";
  write_file(p, text);
  try {
    read_model(p.string());
  } catch (const DataError& e) {
    return std::string(e.what()).substr(p.string().size());
  }
  return "no error";
}

TEST(ModelJson, RefusesForeignNewerAndTruncatedFiles) {
  EXPECT_EQ(error_of(R"({"format":"other","version":1})"),
            R"(: not a resotherm model (expected "format": "resotherm-model"))");
  EXPECT_EQ(error_of(R"({"format":"resotherm-model","version":3})"),
            ": model version 3 is newer than this resotherm reads (2); upgrade resotherm");
  // Read as a 64-bit integer: 2^32 + 1 must not wrap to a readable 1.
  EXPECT_EQ(error_of(R"({"format":"resotherm-model","version":4294967297})"),
            ": model version 4294967297 is newer than this resotherm reads (2); upgrade resotherm");
  EXPECT_EQ(error_of("{\"format\":\"resotherm-model\",\n\"version\":1, \"thermo"),
            ":2:21: not valid JSON (truncated or corrupt model file)");
  EXPECT_EQ(error_of(R"({"format":"resotherm-model","version":1,"thermometer":{"k_hz_per_c":0,"f0_hz":1},"bias":{"coefficients":[]}})"),
            ": thermometer.k_hz_per_c is zero");
  EXPECT_EQ(error_of("[1,2]"), R"(: not a resotherm model (expected "format": "resotherm-model"))");
  // A hand edit that adds a key again: nlohmann kept the last one silently.
  EXPECT_EQ(error_of(R"({"format":"resotherm-model","version":1,"thermometer":{"k_hz_per_c":0.05,"k_hz_per_c":0.06}})"),
            R"(: key "k_hz_per_c" appears twice in one object (an edit left both?))");
}

}  // namespace

namespace {

// The top-level copy of axis 0 is not read when "axes" is there: an edit of
// it alone was ignored without a word.
TEST(ModelJson, ATopLevelCopyThatDiffersFromAxisZeroIsRefused) {
  auto doc = nlohmann::json::parse(resotherm::io::model_to_json(paper()));
  EXPECT_NO_THROW(resotherm::io::model_from_json(doc.dump(), "m.json"));
  doc["thermometer"]["k_hz_per_c"] = 0.06;
  try {
    resotherm::io::model_from_json(doc.dump(), "m.json");
    ADD_FAILURE() << "read";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("m.json: the top-level \"thermometer\" differs from axes[0]'s", 0), 0u)
        << e.what();
  }
}

TEST(ModelJson, ANumberTooLargeIsADataErrorNotACrash) {
  // Found by `make fuzz`: nlohmann throws out_of_range, not parse_error.
  EXPECT_EQ(error_of("38e473271\n"), ": not a valid model file (a number is out of range)");
}

// units.rate: each unit of core/rate_unit.hpp is written as its symbol and
// read back as that unit; a description of an unknown unit is kept as text.
TEST(ModelJson, RateUnitRoundTrips) {
  using resotherm::core::RateUnit;
  using resotherm::model::RateUnitLabel;
  for (const auto& u : resotherm::core::rate_units) {
    GyroModel m = paper();
    m.units.rate = {u.unit, {}};
    const std::string text = resotherm::io::model_to_json(m);
    EXPECT_NE(text.find("\"rate\": \"" + std::string(u.symbol) + "\""), std::string::npos) << text;
    const GyroModel back = resotherm::io::model_from_json(text, "model.json");
    EXPECT_EQ(back.units.rate, (RateUnitLabel{u.unit, {}})) << u.symbol;
    EXPECT_EQ(resotherm::io::model_to_json(back), text);
  }
  GyroModel m = paper();
  m.units.rate = {RateUnit::unknown, "unit of column 'rate_comp'"};
  const std::string text = resotherm::io::model_to_json(m);
  EXPECT_NE(text.find("\"rate\": \"unit of column 'rate_comp'\""), std::string::npos) << text;
  const GyroModel back = resotherm::io::model_from_json(text, "model.json");
  EXPECT_EQ(back.units.rate, m.units.rate);
  EXPECT_EQ(resotherm::io::model_to_json(back), text);
}

// A hand-written units.rate: any spelling the options take is that unit, other text the label.
TEST(ModelJson, RateUnitTextOfAnyModelIsRead) {
  using resotherm::core::RateUnit;
  using resotherm::model::RateUnitLabel;
  const auto rate_of = [](const std::string& units) {
    return resotherm::io::model_from_json(R"({"format":"resotherm-model","version":1,"thermometer":{"k_hz_per_c":0.0536,)"
                                          R"("f0_hz":3837.47},"bias":{"coefficients":[1469.5]},"units":)" + units + "}",
                                          "v1.json")
        .units.rate;
  };
  EXPECT_EQ(rate_of(R"({"rate":"deg/h"})"), (RateUnitLabel{RateUnit::deg_per_h, {}}));
  EXPECT_EQ(rate_of(R"({"rate":"rads"})"), (RateUnitLabel{RateUnit::rad_per_s, {}}));
  EXPECT_EQ(rate_of(R"({"rate":"furlongs per fortnight"})"), (RateUnitLabel{RateUnit::unknown, "furlongs per fortnight"}));
  EXPECT_EQ(rate_of(R"({"rate":""})"), RateUnitLabel{});
  EXPECT_EQ(rate_of(R"({"time":"s"})"), RateUnitLabel{});
  EXPECT_EQ(rate_of(R"({"rate":7})"), RateUnitLabel{});  // not text: as absent
}

}  // namespace
