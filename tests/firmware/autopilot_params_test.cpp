// PX4 and ArduPilot parameter files parsed back and evaluated with the
// stacks' own formulas (in float, as they run): within 1e-6 of the rate
// range of resotherm's model over the clamped temperature range.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numbers>

#include "firmware_test_support.hpp"
#include "resotherm/firmware/ardupilot_params.hpp"
#include "resotherm/firmware/autopilot_bias.hpp"
#include "resotherm/firmware/px4_params.hpp"

namespace {

using namespace fwtest;

// The seed paper's bias, as if against a die temperature sensor.
ExportModel sensor_model(const std::string& unit = "°/h") {
  ExportModel m;
  m.kind = ThermometerKind::sensor;
  m.bias_coefficients = {1474.6, -36.77, -0.249, 0.0021};
  m.rate_unit = resotherm::model::rate_unit_label(unit);
  m.range_min = -10.0;
  m.range_max = 50.0;
  m.provenance = {"test model"};
  return m;
}

double model_bias_rad_s(const ExportModel& m, double t_c) {
  return -compensate_f64(m, t_c, 0.0) * resotherm::core::conversion_factor(m.rate_unit.unit, resotherm::core::RateUnit::rad_per_s);
}

double rate_range_rad_s(const ExportModel& m) {
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i <= 6000; ++i) {
    const double q = model_bias_rad_s(m, m.range_min + (m.range_max - m.range_min) * i / 6000.0);
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  return hi - lo;
}

struct Px4Param {
  double value;
  int type;
};

std::map<std::string, Px4Param> parse_px4(const std::string& text) {
  std::map<std::string, Px4Param> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string field; std::getline(ls, field, '\t');) f.push_back(field);
    EXPECT_EQ(f.size(), 5u) << line;
    if (f.size() != 5) continue;
    EXPECT_EQ(f[0], "1");
    EXPECT_EQ(f[1], "1");
    out[f[2]] = {std::stod(f[3]), std::stoi(f[4])};
  }
  return out;
}

std::map<std::string, double> parse_ardupilot(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    EXPECT_NE(comma, std::string::npos) << line;
    out[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  return out;
}

std::vector<AutopilotAxis> in_slot(const ExportModel& m, int slot = 2) { return {{slot, m}}; }

TEST(Px4Params, ReproduceTheModelInsideTheClampedRange) {
  for (const char* unit : {"°/h", "°/s", "rad/s"}) {
    const ExportModel m = sensor_model(unit);
    Px4ParamsOptions o;
    o.instance = 1;
    o.device_id = 2293768;
    const auto p = parse_px4(export_px4_params(in_slot(m, 1), o));
    ASSERT_EQ(p.count("TC_G_ENABLE"), 1u);
    EXPECT_EQ(p.at("TC_G_ENABLE").value, 1.0);
    EXPECT_EQ(p.at("TC_G_ENABLE").type, 6);
    EXPECT_EQ(p.at("TC_G1_ID").value, 2293768.0);
    EXPECT_EQ(p.at("TC_G1_ID").type, 6);
    EXPECT_EQ(p.count("TC_G1_X0_0"), 0u);  // other axes left alone
    EXPECT_EQ(p.at("TC_G1_X3_1").type, 9);
    const float tref = static_cast<float>(p.at("TC_G1_TREF").value), tmin = static_cast<float>(p.at("TC_G1_TMIN").value),
                tmax = static_cast<float>(p.at("TC_G1_TMAX").value);
    EXPECT_EQ(tmin, -10.0f);
    EXPECT_EQ(tmax, 50.0f);
    float x[4];
    for (int k = 0; k < 4; ++k) x[k] = static_cast<float>(p.at("TC_G1_X" + std::to_string(k) + "_1").value);
    const double tol = 1e-6 * rate_range_rad_s(m);
    double worst = 0.0;
    for (int i = -1000; i <= 7000; ++i) {
      const float t = -10.0f + 0.01f * static_cast<float>(i);  // beyond the range too: PX4 clamps
      // TemperatureCompensation::calc_thermal_offsets_3D, in float as PX4 runs it
      const float dt = std::clamp(t, tmin, tmax) - tref;
      const float dt2 = dt * dt, dt3 = dt2 * dt;
      const float offset = x[0] + x[1] * dt + x[2] * dt2 + x[3] * dt3;
      const double want = model_bias_rad_s(m, std::clamp(static_cast<double>(t), m.range_min, m.range_max));
      worst = std::max(worst, std::fabs(static_cast<double>(offset) - want));
    }
    EXPECT_LE(worst, tol) << unit;
    std::printf("[measured] PX4 (%s): worst |offset - q| %.3g rad/s = %.3g of the rate range\n", unit, worst,
                worst / rate_range_rad_s(m));
    EXPECT_GT(rate_range_rad_s(m), 0.0);
  }
}

TEST(ArduPilotParams, ReproduceTheModelWithTheBootOffsets) {
  const ExportModel m = sensor_model("°/h");
  ArduPilotParamsOptions o;
  o.instance = 2;
  const std::string text = export_ardupilot_params(in_slot(m, 0), o);
  const auto p = parse_ardupilot(text);
  EXPECT_EQ(p.at("INS_TCAL2_ENABLE"), 1.0);
  EXPECT_EQ(p.at("INS_TCAL2_TMIN"), -10.0);
  EXPECT_EQ(p.at("INS_TCAL2_TMAX"), 50.0);
  EXPECT_EQ(p.count("INS_TCAL2_GYR1_Y"), 0u);
  EXPECT_NE(text.find("35 degC"), std::string::npos);
  float c[3];
  for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(p.at("INS_TCAL2_GYR" + std::to_string(k + 1) + "_X"));
  // AP_InertialSensor_TCal::polynomial_eval, in float.
  auto poly = [&](float tdiff) { return (c[0] + (c[1] + c[2] * tdiff) * tdiff) * tdiff * 1.0e-6f; };
  const float tmin = static_cast<float>(p.at("INS_TCAL2_TMIN")), tmax = static_cast<float>(p.at("INS_TCAL2_TMAX"));
  const double tol = 1e-6 * rate_range_rad_s(m);
  for (float t_cal : {22.0f, -10.0f, 41.5f}) {
    // The boot-time gyro offsets at T_cal hold the constant term: q(T_cal).
    const float gyroffs = static_cast<float>(model_bias_rad_s(m, t_cal));
    double worst = 0.0;
    for (int i = -1000; i <= 7000; ++i) {
      const float t = -10.0f + 0.01f * static_cast<float>(i);
      // correct_sensor: v -= P(T - 35) - P(T_cal - 35), after the offsets
      const float removed = gyroffs + poly(std::clamp(t, tmin, tmax) - 35.0f) - poly(std::clamp(t_cal, tmin, tmax) - 35.0f);
      const double want = model_bias_rad_s(m, std::clamp(static_cast<double>(t), m.range_min, m.range_max));
      worst = std::max(worst, std::fabs(static_cast<double>(removed) - want));
    }
    EXPECT_LE(worst, tol) << "T_cal " << t_cal;
    std::printf("[measured] ArduPilot (T_cal %g degC): worst %.3g rad/s = %.3g of the rate range\n", t_cal, worst,
                worst / rate_range_rad_s(m));
  }
}

TEST(AutopilotParams, RefuseWhatTheStacksCannotRepresentAndSayWhy) {
  auto reason = [](const ExportModel& m) {
    try {
      export_px4_params(in_slot(m));
    } catch (const ExportError& e) {
      std::string px4 = e.what();
      try {
        export_ardupilot_params(in_slot(m));
      } catch (const ExportError& e2) {
        return px4 + " | " + e2.what();
      }
      return px4 + " | accepted by ArduPilot";
    }
    return std::string("accepted");
  };
  EXPECT_NE(reason(paper_gyro()).find("thermometer is 'frequency'"), std::string::npos) << reason(paper_gyro());
  ExportModel m = sensor_model();
  m.bias_coefficients.push_back(1e-5);
  EXPECT_NE(reason(m).find("order 3 at most; the model's has order 4"), std::string::npos) << reason(m);
  m = sensor_model();
  m.scale_factor_ppm = {10.0};
  EXPECT_NE(reason(m).find("scale factor"), std::string::npos);
  m = sensor_model();
  m.rate_term = RateTerm{1.0, 30.0};
  EXPECT_NE(reason(m).find("dT/dt"), std::string::npos);
  m = sensor_model("mV");
  EXPECT_NE(reason(m).find("rate unit 'mV' is not one of °/h, °/s, m°/s, rad/s"), std::string::npos) << reason(m);
  EXPECT_EQ(reason(m).find("accepted"), std::string::npos);
  EXPECT_EQ(reason(sensor_model()), "accepted");
}

TEST(AutopilotParams, LowerOrdersLeaveTheHigherCoefficientsZero) {
  ExportModel m = sensor_model("rad/s");
  m.bias_coefficients = {0.001, 2e-5};
  const auto p = parse_px4(export_px4_params(in_slot(m)));
  EXPECT_EQ(p.at("TC_G0_X2_2").value, 0.0);
  EXPECT_EQ(p.at("TC_G0_X3_2").value, 0.0);
  EXPECT_FLOAT_EQ(static_cast<float>(p.at("TC_G0_X1_2").value), 2e-5f);
  EXPECT_FLOAT_EQ(static_cast<float>(p.at("TC_G0_X0_2").value), static_cast<float>(0.001 + 2e-5 * 20.0));
}

}  // namespace

// Three axes of one die sensor: each in its own slot, each reproducing its
// own model with PX4's and ArduPilot's formulas; TMIN/TMAX are the ranges'
// intersection (one per sensor).
TEST(AutopilotParams, WriteEveryAxisInItsOwnSlot) {
  std::vector<AutopilotAxis> axes;
  for (int slot = 0; slot < 3; ++slot) {
    ExportModel m = sensor_model("°/s");
    for (double& c : m.bias_coefficients) c *= 1e-3 * (slot + 1) * (slot == 1 ? -1.0 : 1.0);
    m.range_min = -10.0 + slot;  // the shared range: -8 .. 48
    m.range_max = 50.0 - slot;
    axes.push_back({slot, m});
  }
  const auto p = parse_px4(export_px4_params(axes));
  EXPECT_EQ(p.at("TC_G0_TMIN").value, -8.0);
  EXPECT_EQ(p.at("TC_G0_TMAX").value, 48.0);
  const auto ap = parse_ardupilot(export_ardupilot_params(axes));
  EXPECT_EQ(ap.at("INS_TCAL1_TMIN"), -8.0);
  const float tref = static_cast<float>(p.at("TC_G0_TREF").value);
  for (const AutopilotAxis& a : axes) {
    float x[4], c[3];
    for (int k = 0; k < 4; ++k) x[k] = static_cast<float>(p.at(fmt::format("TC_G0_X{}_{}", k, a.slot)).value);
    for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(ap.at(fmt::format("INS_TCAL1_GYR{}_{}", k + 1, "XYZ"[a.slot])));
    const double tol = 1e-6 * rate_range_rad_s(a.model);
    double worst_px4 = 0.0, worst_ap = 0.0;
    const double q35 = model_bias_rad_s(a.model, 35.0);
    for (int i = 0; i <= 5600; ++i) {
      const float t = -8.0f + 0.01f * static_cast<float>(i);
      const float dt = t - tref;
      const float offset = x[0] + x[1] * dt + x[2] * dt * dt + x[3] * dt * dt * dt;
      const float td = t - 35.0f;
      const float poly = (c[0] + (c[1] + c[2] * td) * td) * td * 1.0e-6f;
      const double want = model_bias_rad_s(a.model, t);
      worst_px4 = std::max(worst_px4, std::fabs(static_cast<double>(offset) - want));
      worst_ap = std::max(worst_ap, std::fabs(q35 + static_cast<double>(poly) - want));
    }
    EXPECT_LE(worst_px4, tol) << "slot " << a.slot;
    EXPECT_LE(worst_ap, tol) << "slot " << a.slot;
  }
}

TEST(AutopilotParams, RefuseASlotTwiceAndRangesThatDoNotOverlap) {
  const ExportModel m = sensor_model();
  EXPECT_THROW(export_px4_params({{0, m}, {0, m}}), ExportError);
  EXPECT_THROW(export_px4_params({{3, m}}), ExportError);
  EXPECT_THROW(export_ardupilot_params({}), ExportError);
  ExportModel hot = m;
  hot.range_min = 60.0;
  hot.range_max = 80.0;
  try {
    export_px4_params({{0, m}, {1, hot}});
    ADD_FAILURE() << "accepted";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("do not overlap"), std::string::npos) << e.what();
  }
}

// A model it cannot represent is bad data (ExportError, a DataError: the
// command names the model); an instance outside the stack's is a request
// that cannot be met.
TEST(AutopilotParams, TellAModelItCannotRepresentFromAnOptionOutOfRange) {
  const ExportModel m = sensor_model();
  ExportModel with_scale_factor = m;
  with_scale_factor.scale_factor_ppm = {1.0};
  EXPECT_THROW(export_px4_params({{0, with_scale_factor}}), resotherm::DataError);
  Px4ParamsOptions px4;
  px4.instance = 4;
  EXPECT_THROW(export_px4_params({{0, m}}, px4), resotherm::RequestError);
  ArduPilotParamsOptions ardupilot;
  ardupilot.instance = 0;
  EXPECT_THROW(export_ardupilot_params({{0, m}}, ardupilot), resotherm::RequestError);
}

// A provenance line (a file name) with a line break cannot add a parameter.
TEST(AutopilotParams, AProvenanceLineBreakStaysInItsComment) {
  ExportModel m = sensor_model();
  m.provenance = {"model: a\n1\t1\tTC_G_ENABLE\t0\t6\nINS_TCAL1_ENABLE,0"};
  const auto px4 = parse_px4(export_px4_params(in_slot(m)));
  EXPECT_EQ(px4.at("TC_G_ENABLE").value, 1.0);
  const auto ap = parse_ardupilot(export_ardupilot_params(in_slot(m)));
  EXPECT_EQ(ap.at("INS_TCAL1_ENABLE"), 1.0);
}
