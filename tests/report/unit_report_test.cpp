// The unit page from typed inputs: which sections a calibration and a run
// give and in what order, the headline's noise terms taken from the same
// typed rows as the noise table, the ideal compensation named by its
// source, and the verdicts' count.
#include "resotherm/report/unit_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "resotherm/analysis/allan_deviation.hpp"

namespace ra = resotherm::analysis;
namespace rm = resotherm::model;
using namespace resotherm::report;

namespace {

rm::GyroModel paper_model() {
  rm::GyroModel m;
  rm::AxisModel a;
  a.thermometer.k_hz_per_c = 0.0536;
  a.thermometer.f0_hz = 3837.47;
  a.bias.coefficients = {1469.5, -36.92, -0.25};
  for (double t : {-10.0, 10.0, 30.0, 50.0})
    a.points.push_back({t, 3837.47 + 0.0536 * t, 1469.5 - 36.92 * t - 0.25 * t * t});
  m.axes.push_back(a);
  m.method = "plateaus";
  m.units.rate = {resotherm::core::RateUnit::deg_per_h, {}};
  return m;
}

std::vector<std::string> headings(const UnitPage& p) {
  std::vector<std::string> h;
  for (const auto& s : p.html.sections) h.push_back(s.heading);
  return h;
}

const Section& section(const UnitPage& p, const std::string& heading) {
  const auto it = std::find_if(p.html.sections.begin(), p.html.sections.end(),
                               [&](const Section& s) { return s.heading == heading; });
  if (it == p.html.sections.end()) throw std::runtime_error("no section " + heading);
  return *it;
}

// White rate noise of density n_dph·√s per sample at 1 Hz, plus a drift.
std::vector<double> white(std::size_t n, double sigma, double drift_per_s, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = g(rng) + drift_per_s * static_cast<double>(i);
  return y;
}

AllanCurve allan(const std::vector<double>& y) {
  AllanCurve a;
  a.dev = ra::deviation(ra::Statistic::oadev, y, 1.0);
  a.noise = ra::read_noise_parameters(a.dev);
  return a;
}

Series averages(const std::vector<double>& y, std::size_t m) {
  std::vector<double> t(y.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i);
  return block_averages(t, y, m);
}

UnitPageInput run_input() {
  UnitPageInput in;
  in.model = paper_model();
  in.rate_unit = "°/h";
  in.generator = "resotherm test";
  const auto raw = white(20000, 3.0, 1e-3, 1), comp = white(20000, 3.0, 0.0, 2);
  RunPage r;
  r.path = "run.csv";
  r.samples = raw.size();
  r.tau0_s = 1.0;
  r.tau_s = 10.0;
  r.raw_averages = averages(raw, 10);
  r.compensated_averages = averages(comp, 10);
  r.temp_hat = averages(std::vector<double>(raw.size(), 25.0), 10);
  r.before = ra::bias_stability(raw, 1.0, {.tau_s = 10.0});
  r.after = ra::bias_stability(comp, 1.0, {.tau_s = 10.0});
  r.ideal = Compensation{r.after, r.compensated_averages};
  r.ideal_source = IdealSource::true_bias;
  r.deg_per_hour = true;
  r.allan_before = allan(raw);
  r.allan_after = allan(comp);
  r.statistics.push_back({ra::Statistic::oadev, r.allan_before, r.allan_after});
  in.run = r;
  return in;
}

}  // namespace

TEST(UnitPage, CalibrationOnlyHasTheModelAndItsTwoFigures) {
  UnitPageInput in;
  in.model = paper_model();
  in.rate_unit = "°/h";
  const UnitPage p = unit_page(in);
  EXPECT_EQ(headings(p), (std::vector<std::string>{"Calibration", "Model JSON"}));
  ASSERT_EQ(p.figures.size(), 4u);  // thermometer and bias, wide and narrow
  EXPECT_EQ(p.figures[0].name, "thermometer");
  EXPECT_EQ(p.figures[3].name, "bias_narrow");
  EXPECT_EQ(section(p, "Calibration").paragraphs.at(0), "4 soaked plateaus from the calibration.");
  EXPECT_EQ(p.html.subtitle, "Model from calibrate");
}

TEST(UnitPage, ARunAddsSummaryStabilityAndComparison) {
  const UnitPage p = unit_page(run_input());
  EXPECT_EQ(headings(p), (std::vector<std::string>{"Summary", "Calibration", "Run: before and after compensation",
                                                   "Stability and noise", "Sensorless against case sensor against ideal",
                                                   "Model JSON"}));
  // N in the headline is the noise table's row, in °/√h for a rate in °/h.
  const Table& noise = section(p, "Stability and noise").tables.at(1);
  const auto n_row = std::find_if(noise.rows.begin(), noise.rows.end(), [](const auto& r) { return r[0][0] == 'N'; });
  ASSERT_NE(n_row, noise.rows.end());
  EXPECT_EQ((*n_row)[3], "°/√h");
  const double n_dph_rts = std::stod((*n_row)[2]);
  EXPECT_NEAR(n_dph_rts, 3.0 / 60.0, 0.1 * 3.0 / 60.0);  // white noise σ = 3 °/h per 1 s sample
  const Table& headline = section(p, "Summary").tables.at(0);
  const auto h_row = std::find_if(headline.rows.begin(), headline.rows.end(),
                                  [&](const auto& r) { return r[0] == (*n_row)[0]; });
  ASSERT_NE(h_row, headline.rows.end());
  EXPECT_EQ((*h_row)[2], (*n_row)[2]);
  EXPECT_EQ((*h_row)[4], "°/√h");
  // The ideal compensation by its source, in the table and the text.
  const Table& st = section(p, "Stability and noise").tables.at(0);
  EXPECT_EQ(st.rows.back().at(0), "after, ideal (true bias removed)");
  const auto& text = section(p, "Sensorless against case sensor against ideal").paragraphs.at(0);
  EXPECT_NE(text.find(" Ideal: true bias removed."), std::string::npos) << text;
  // Run, stability and comparison figures after the calibration's two, each wide and narrow.
  ASSERT_EQ(p.figures.size(), 10u);
  EXPECT_EQ(p.figures[4].name, "run");
  EXPECT_EQ(p.figures[6].name, "adev");
  EXPECT_EQ(p.figures[8].name, "comparison");
}

// N's slope line (σ = N/√τ, analysis::slope_line_deviation) is marked at
// τ = 1 s, where the standard reads it: the mark sits at N's line value.
TEST(UnitPage, NIsMarkedWhereTheStandardReadsIt) {
  const UnitPageInput in = run_input();
  const UnitPage p = unit_page(in);
  const auto& n = in.run->allan_after.noise->angle_random_walk_u_rts;
  ASSERT_TRUE(n.found);
  const Figure& adev = p.figures.at(6);
  const auto mark = std::find_if(adev.data.begin(), adev.data.end(), [](const DataSet& d) {
    return d.name.size() > 5 && d.name.ends_with("_mark") && d.values.at(0).at(0) == 1.0;
  });
  ASSERT_NE(mark, adev.data.end());
  EXPECT_DOUBLE_EQ(mark->values.at(1).at(0), n.line_value);
  EXPECT_NE(adev.body.find("after: N, slope −1/2 (read at τ = 1 s)"), std::string::npos);
}

TEST(UnitPage, VerdictsComeFirstWithTheirCount) {
  UnitPageInput in = run_input();
  in.limits_path = "limits.json";
  in.verdicts = {{"k_hz_per_c", Verdict::Status::pass, "k ok"}, {"arw_after", Verdict::Status::fail, "arw high"}};
  const UnitPage p = unit_page(in);
  ASSERT_FALSE(p.html.sections.empty());
  EXPECT_EQ(p.html.sections[0].heading, "Verdict against limits");
  EXPECT_EQ(p.html.sections[0].paragraphs.at(0), "1 of 2 limits met, 1 failed (limits: limits.json).");
  EXPECT_EQ(p.html.sections[0].verdicts.size(), 2u);
}
