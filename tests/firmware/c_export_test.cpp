// The exported C compiled with the host gcc (strict C99 flags) and run by the
// harness of tests/firmware/target/: bit for bit the C++ twins, the double
// path the core and `resotherm compensate`, the float path within 0.01 °/h.
#include "resotherm/firmware/c_export.hpp"

#include <gtest/gtest.h>

#include "firmware_test_support.hpp"
#include "resotherm/io/model_json.hpp"

namespace {

using namespace fwtest;

ExportModel none_with_rate_term() {
  ExportModel m;
  m.kind = ThermometerKind::none;
  m.freq_ref_hz = 4100.0;
  m.bias_coefficients = {-12.0, 310.0, -45.0};
  m.rate_term = RateTerm{-3.0, 25.0};
  m.range_min = 4098.6;
  m.range_max = 4102.9;
  return m;
}

struct Measured {
  double f32_max_abs_in_range = 0.0;  // |f32 − f64| over the calibrated range, rate unit
  double f32_max_abs_beyond = 0.0;
  double step32_max_abs_in_range = 0.0;  // the dT/dt path: |step_f32 − step_f64|
};

// Runs the model through the host C and checks it against the C++ twins.
Measured check_host(const std::string& name, const ExportModel& m, bool trajectory) {
  const std::string dir = scratch(name);
  const FloatProgram p = make_float_program(m);
  Cases c = make_cases(m, p, 4000, 11, trajectory);
  export_into(dir, m, c);
  const bool step = m.rate_term.has_value();
  const auto rows = parse_rows(host_build_and_run(dir), step);
  EXPECT_EQ(rows.size(), c.in64.size()) << name;
  Measured out;
  FloatRateState s32;
  DoubleRateState s64;
  init_rate_state_f32(p, s32, static_cast<float>(c.dt_s));
  init_rate_state_f64(m, s64, c.dt_s);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const float e32 = compensate_f32(p, c.in32[i], c.rate[i]);
    const double e64 = compensate_f64(m, c.in64[i], c.rate[i]);
    EXPECT_EQ(r.f32, e32) << name << " case " << i;
    EXPECT_EQ(r.f64, e64) << name << " case " << i;
    EXPECT_EQ(r.in32, in_range_f32(p, c.in32[i]) ? 1 : 0) << name << " case " << i;
    EXPECT_EQ(r.in64, in_range_f64(m, c.in64[i]) ? 1 : 0) << name << " case " << i;
    if (step) {
      EXPECT_EQ(r.step32, compensate_step_f32(p, s32, c.in32[i], c.rate[i])) << name << " case " << i;
      EXPECT_EQ(r.step64, compensate_step_f64(m, s64, c.in64[i], c.rate[i])) << name << " case " << i;
    }
    if (step && r.in64)
      out.step32_max_abs_in_range =
          std::max(out.step32_max_abs_in_range, std::fabs(static_cast<double>(r.step32) - r.step64));
    const double d = std::fabs(static_cast<double>(r.f32) - r.f64);
    if (r.in64)
      out.f32_max_abs_in_range = std::max(out.f32_max_abs_in_range, d);
    else
      out.f32_max_abs_beyond = std::max(out.f32_max_abs_beyond, d);
  }
  return out;
}

TEST(CLiterals, RoundTrip) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<double>(i % 40 - 20));
    EXPECT_EQ(std::strtod(c_double_literal(v).c_str(), nullptr), v);
    const float f = static_cast<float>(v);
    const std::string fl = c_float_literal(f);
    ASSERT_EQ(fl.back(), 'f');
    EXPECT_EQ(std::strtof(fl.substr(0, fl.size() - 1).c_str(), nullptr), f);
  }
  EXPECT_EQ(c_double_literal(3837.0), "3837.0");  // an int literal would change the arithmetic
  EXPECT_EQ(c_float_literal(2.0f), "2.0f");
}

TEST(CExport, RefusesAPrefixThatIsNotACIdentifier) {
  CExportOptions o;
  o.prefix = "9lives";
  EXPECT_THROW(export_c(paper_gyro(), o), resotherm::RequestError);  // an option, not the model
  o.prefix = "a-b";
  EXPECT_THROW(export_c(paper_gyro(), o), resotherm::RequestError);
}

TEST(CExport, HeaderDocumentsModelRangeAndProvenance) {
  CExportOptions o;
  o.prefix = "gyro_z";
  o.sweep_points = 1u << 16;
  const CExport e = export_c(paper_gyro(), o);
  EXPECT_EQ(e.header_name, "gyro_z.h");
  EXPECT_NE(e.header.find("#define GYRO_Z_FREQ_REF_HZ 3838.53"), std::string::npos);
  EXPECT_NE(e.header.find("float gyro_z_compensate_f32(float freq_offset_hz, float rate);"), std::string::npos);
  EXPECT_NE(e.header.find("double gyro_z_compensate_f64(double freq_hz, double rate);"), std::string::npos);
  EXPECT_NE(e.header.find("seed paper gyro"), std::string::npos);
  EXPECT_NE(e.header.find("°/h"), std::string::npos);
  EXPECT_NE(e.header.find("Calibrated range: 3836.92"), std::string::npos);
  EXPECT_EQ(e.source.find("malloc"), std::string::npos);
  EXPECT_EQ(e.source.find("#include"), e.source.rfind("#include"));  // its own header only: no libm, no libc
  EXPECT_NE(e.source.find("#include \"gyro_z.h\""), std::string::npos);
  EXPECT_EQ(e.source.find("static "), std::string::npos);  // no state of its own
}

TEST(HostC, PaperGyro) {
  const Measured r = check_host("paper", paper_gyro(), false);
  EXPECT_LE(r.f32_max_abs_in_range, 0.01);
  std::printf("[measured] paper gyro, host: f32 max |f32 - f64| in range %.3g °/h, beyond %.3g °/h\n",
              r.f32_max_abs_in_range, r.f32_max_abs_beyond);
}

TEST(HostC, FiveKilohertzNegativeK) {
  const Measured r = check_host("five_khz", five_khz_negative_k(), false);
  EXPECT_LE(r.f32_max_abs_in_range, 0.01);
  std::printf("[measured] 5 kHz k<0, host: f32 max |f32 - f64| in range %.3g °/h, beyond %.3g °/h\n",
              r.f32_max_abs_in_range, r.f32_max_abs_beyond);
}

TEST(HostC, SensorWithScaleFactorAndRateTerm) {
  const Measured r = check_host("sensor_sf_rate", sensor_with_everything(), true);
  EXPECT_LE(r.f32_max_abs_in_range, 0.01);
  EXPECT_LE(r.step32_max_abs_in_range, 0.01);
  std::printf("[measured] sensor + SF + dT/dt, host: f32 %.3g, step f32 %.3g °/h from double\n", r.f32_max_abs_in_range,
              r.step32_max_abs_in_range);
}

TEST(HostC, NoThermometerWithRateTerm) {
  const Measured r = check_host("none_rate", none_with_rate_term(), true);
  EXPECT_LE(r.f32_max_abs_in_range, 0.01);
  EXPECT_LE(r.step32_max_abs_in_range, 0.01);
  std::printf("[measured] kind none + dT/dt, host: f32 %.3g, step f32 %.3g from double\n", r.f32_max_abs_in_range,
              r.step32_max_abs_in_range);
}

TEST(HostC, EmptyBiasCompilesClean) {
  ExportModel m = paper_gyro();
  m.bias_coefficients.clear();
  check_host("empty_bias", m, false);
}

// Model strings end up in the exported comments: none may end or nest a
// comment, splice a line (the trigraph ??/ is a backslash in C99) or fail
// the strict flags.
TEST(HostC, HostileModelStringsCompileClean) {
  ExportModel m = paper_gyro();
  m.rate_unit = {resotherm::core::RateUnit::unknown, "°/h /* ?\?/"};
  m.frequency_unit = "Hz */ int evil;";
  m.temperature_unit = "degC\\";
  m.provenance = {"input: /data/run*/x.csv", "?\?/", "a/*b*/c", "line\nbreak \x1b[2J", "bytes \xff\xfe", "tail ?\?/"};
  const std::string dir = scratch("hostile_strings");
  const CExport e = export_into(dir, m, make_cases(m, make_float_program(m), 4000, 11, false));
  EXPECT_EQ(e.header.find("*/ int evil"), std::string::npos);
  EXPECT_NE(e.header.find("Hz * / int evil;"), std::string::npos) << e.header;
  EXPECT_FALSE(host_build_and_run(dir).empty());
}

// The CLI end to end: MODEL.json -> `resotherm export` -> gcc -> harness,
// against `resotherm compensate` on the same samples.
TEST(HostC, ExportedDoubleEqualsResothermCompensate) {
  int n = 0;
  for (const ExportModel& m : {paper_gyro(), five_khz_negative_k()}) {
    const std::string dir = scratch("cli_compensate_" + std::to_string(n++));
    resotherm::model::GyroModel doc;
    auto& axis = doc.axes.emplace_back();
    axis.thermometer.k_hz_per_c = m.k_hz_per_c;
    axis.thermometer.f0_hz = m.f0_hz;
    axis.bias.coefficients = m.bias_coefficients;
    axis.range.freq_min_hz = m.range_min;
    axis.range.freq_max_hz = m.range_max;
    resotherm::io::write_model(dir + "/model.json", doc);
    std::string log;
    ASSERT_EQ(run(std::string(RESOTHERM_EXE) + " export --model " + q(dir + "/model.json") + " --format c --prefix rtm --out " +
                      q(dir) + " 2>&1",
                  &log),
              0)
        << log;
    EXPECT_NE(log.find("float path: worst |error| over the calibrated range"), std::string::npos) << log;
    const FloatProgram p = make_float_program(m);
    const Cases c = make_cases(m, p, 5000, 23);
    write_file(dir + "/cases.h", cases_header(c));
    std::string csv = "freq_hz,rate_dph\n";
    char buf[80];
    for (std::size_t i = 0; i < c.in64.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", c.in64[i], static_cast<double>(c.rate[i]));
      csv += buf;
    }
    write_file(dir + "/in.csv", csv);
    ASSERT_EQ(run(std::string(RESOTHERM_EXE) + " compensate --model " + q(dir + "/model.json") + " --input " + q(dir + "/in.csv") +
                      " --out " + q(dir + "/out.csv") + " 2>&1",
                  &log),
              0)
        << log;
    const auto rows = parse_rows(host_build_and_run(dir), false);
    ASSERT_EQ(rows.size(), c.in64.size());
    std::istringstream comp(read_file(dir + "/out.csv"));
    std::string line;
    std::getline(comp, line);  // header
    double worst_rel = 0.0, worst32 = 0.0;
    std::size_t same_bits = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ASSERT_TRUE(std::getline(comp, line));
      const double ref = std::strtod(line.substr(line.rfind(',') + 1).c_str(), nullptr);
      worst_rel = std::max(worst_rel, std::fabs(rows[i].f64 - ref) / std::max(std::fabs(ref), 1e-300));
      if (rows[i].f64 == ref) ++same_bits;
      if (rows[i].in64) worst32 = std::max(worst32, std::fabs(static_cast<double>(rows[i].f32) - ref));
    }
    EXPECT_LE(worst_rel, 1e-12);
    EXPECT_EQ(same_bits, rows.size());  // in fact the same bits
    EXPECT_LE(worst32, 0.01);
    std::printf("[measured] model %d vs resotherm compensate: f64 max rel diff %.3g (%zu/%zu identical), f32 max abs in range %.3g °/h\n",
                n, worst_rel, same_bits, rows.size(), worst32);
  }
}

}  // namespace
