// Each figure kind renders through gnuplot with labelled axes (units in
// them), a key entry per curve, and only the curves that have data.
#include "resotherm/report/figures.hpp"
#include "resotherm/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include "support/cli.hpp"
#include "support/svg_text.hpp"

using namespace resotherm::report;
using resotherm::test::read_file;
using resotherm::test::scratch_dir;

namespace {

std::string render_one(const Figure& f) {
  const auto dir = scratch_dir();
  const auto r = render_figures({f}, dir);
  return read_file(r.at(0).svg);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// gnuplot's SVG names each keyed curve in a <title> of its plot group.
bool keyed(const std::string& svg, const std::string& title) { return has(svg, "<title>" + title + "</title>"); }

}  // namespace

TEST(ThermometerFigure, ShowsFrequencyAgainstTemperatureWithFitAndResiduals) {
  ThermometerFigureInput in;
  in.k_hz_per_c = 0.0536;
  in.f0_hz = 3837.47;
  for (int t = -10; t <= 50; t += 10) {
    in.plateau_temp_c.push_back(t);
    in.plateau_freq_hz.push_back(3837.47 + 0.0536 * t + 0.001 * std::sin(t));
  }
  in.log_temp_c = {-10, 0, 10};
  in.log_freq_hz = {3836.9, 3837.5, 3838.0};
  const Figure f = thermometer_figure(in);
  ASSERT_EQ(f.data.size(), 2u);
  // Residuals in mHz: f − (k·T + f0).
  EXPECT_NEAR(f.data[1].values[2][1], 1.0 * std::sin(0.0), 1e-6);
  EXPECT_NEAR(f.data[1].values[2][6], 1.0 * std::sin(50.0), 1e-6);
  const std::string svg = render_one(f);
  EXPECT_TRUE(has(svg, "Chamber temperature T (°C)"));
  EXPECT_TRUE(has(svg, "Frequency f (Hz)"));
  EXPECT_TRUE(has(svg, "Residual (mHz)"));
  EXPECT_TRUE(keyed(svg, "plateau means"));
  EXPECT_TRUE(keyed(svg, "chamber log"));
}

TEST(ThermometerFigure, WithoutALogDrawsOnlyThePlateaus) {
  ThermometerFigureInput in{0.05, 4000.0, {0, 10}, {4000.0, 4000.5}, {}, {}};
  const Figure f = thermometer_figure(in);
  ASSERT_EQ(f.data.size(), 1u);
  EXPECT_EQ(f.data[0].name, "plateaus");
  EXPECT_FALSE(has(f.body, "thermometer_log.dat"));
  EXPECT_THROW(thermometer_figure(ThermometerFigureInput{}), resotherm::DataError);
}

TEST(BiasFigure, ShowsTheFitTheResidualsAndTheCalibratedRange) {
  BiasFigureInput in;
  in.coefficients = {1469.5, -36.92, -0.25};
  in.range_min_c = -10;
  in.range_max_c = 50;
  in.plateau_temp_c = {-10, 20, 50};
  in.plateau_bias = {1469.5 + 369.2 - 25 + 0.5, 1469.5 - 738.4 - 100, 1469.5 - 1846 - 625};
  in.rate_unit = "°/h";
  const Figure f = bias_figure(in);
  EXPECT_NEAR(f.data[0].values[2][0], 0.5, 1e-9);  // residual = bias − q(T̂)
  EXPECT_NEAR(f.data[0].values[2][1], 0.0, 1e-9);
  const std::string svg = render_one(f);
  EXPECT_TRUE(has(svg, "Bias (°/h)"));
  EXPECT_TRUE(has(svg, "Residual (°/h)"));
  EXPECT_TRUE(has(svg, "(°C)"));
  EXPECT_TRUE(keyed(svg, "calibrated range"));
  EXPECT_TRUE(keyed(svg, "fit q(T̂)"));
}

TEST(BiasFigure, ARateUnitWithLineBreaksRunsNoCommandInGnuplot) {
  BiasFigureInput in;
  in.coefficients = {1.0, 0.5};
  in.range_min_c = -10;
  in.range_max_c = 50;
  in.plateau_temp_c = {-10, 20, 50};
  in.plateau_bias = {-4, 11, 26};
  const auto marker = scratch_dir() / "ran";
  in.rate_unit = "x\nsystem \"touch " + marker.string() + "\"\n# \\";
  const std::string svg = render_one(bias_figure(in));
  EXPECT_FALSE(std::filesystem::exists(marker));
  EXPECT_TRUE(has(svg, "Bias (x system"));
}

TEST(TimeSeriesFigure, PutsTimeInHoursForALongRunAndKeysEveryCurve) {
  std::vector<double> t, raw, comp;
  for (int i = 0; i < 7200; ++i) {
    t.push_back(i * 3.0);
    raw.push_back(300 + 100 * std::sin(i * 1e-3));
    comp.push_back(std::cos(i * 0.1));
  }
  TimeSeriesFigureInput in;
  in.raw = min_max_envelope(t, raw, 500);
  in.compensated = min_max_envelope(t, comp, 500);
  in.raw_averages = block_averages(t, raw, 10);
  in.compensated_averages = block_averages(t, comp, 10);
  in.temperatures.push_back({"T̂ from the resonance frequency", block_averages(t, raw, 10)});
  in.tau_s = 30;
  const Figure f = time_series_figure(in);
  EXPECT_EQ(f.data[0].columns[0], "time_h");
  EXPECT_DOUBLE_EQ(f.data[2].values[0].back(), in.raw_averages.x.back() / 3600.0);
  const std::string svg = render_one(f);
  EXPECT_TRUE(has(svg, "Time (h)"));
  EXPECT_TRUE(has(svg, "Rate (°/h)"));
  EXPECT_TRUE(has(svg, "Temperature (°C)"));
  EXPECT_TRUE(keyed(svg, "raw, τ = 30 s averages"));
  EXPECT_TRUE(keyed(svg, "compensated, τ = 30 s averages"));
}

TEST(DeviationFigure, IsLogLogWithBandsSlopesAndAMarkWhereEachWasRead) {
  DeviationFigureInput in;
  DeviationCurve c{"after compensation", {1, 2, 4, 8}, {4, 2.9, 2.0, 1.4}, {3.5, 2.5, 1.6, 1.0}, {4.5, 3.3, 2.4, 1.8}};
  in.curves.push_back(c);
  in.slopes.push_back({"N, slope −1/2", {1, 8}, {4, 4 / std::sqrt(8.0)}, 1.0, 4.0});
  const Figure f = deviation_figure(in);
  EXPECT_TRUE(has(f.body, "set logscale xy"));
  EXPECT_TRUE(has(f.body, "set xrange [1:10]"));  // whole decades
  const std::string svg = render_one(f);
  EXPECT_TRUE(has(svg, "Averaging time τ (s)"));
  EXPECT_TRUE(has(svg, "σ(τ) (°/h)"));
  EXPECT_TRUE(keyed(svg, "after compensation, 68 % confidence"));
  EXPECT_TRUE(keyed(svg, "N, slope −1/2"));
}

TEST(ComparisonFigure, DrawsEachCurveAndItsDifferenceFromTheIdeal) {
  Series a{{0, 10, 20}, {1, 2, 3}}, ideal{{0, 10, 20}, {1, 1, 1}};
  ComparisonFigureInput in{{{"sensorless", a}, {"ideal", ideal}}, 1, 10.0, "°/h"};
  const Figure f = comparison_figure(in);
  ASSERT_EQ(f.data[0].values.size(), 3u);
  EXPECT_EQ(f.data[0].values[2], (std::vector<double>{0, 1, 2}));
  const std::string svg = render_one(f);
  EXPECT_TRUE(keyed(svg, "sensorless − ideal"));
  EXPECT_TRUE(has(svg, "Difference (°/h)"));
  EXPECT_TRUE(has(svg, "Time (s)"));
}

TEST(TimeAxis, ChoosesSecondsMinutesOrHoursBySpan) {
  EXPECT_EQ(choose_time_axis(100).unit, "s");
  EXPECT_EQ(choose_time_axis(3600).unit, "min");
  EXPECT_EQ(choose_time_axis(6 * 3600).unit, "h");
  EXPECT_EQ(choose_time_axis(6 * 3600).divisor, 3600.0);
}

namespace {

// The demo's shape: a raw rate of ~627 °/h swinging by tens of °/h with the
// temperature, compensated to a ~1 °/h drift, 6 h at 1 Hz.
TimeSeriesFigureInput paper_like_run() {
  std::vector<double> t, raw, comp, temp;
  for (int i = 0; i < 21600; ++i) {
    t.push_back(i);
    const double drift = std::sin(2 * M_PI * i / 21600.0);
    raw.push_back(627 + 40 * drift + 5 * std::sin(i * 1.7));
    comp.push_back(0.8 * drift + 5 * std::sin(i * 1.7));
    temp.push_back(25 + 3 * drift);
  }
  TimeSeriesFigureInput in;
  in.raw = min_max_envelope(t, raw, 2000);
  in.compensated = min_max_envelope(t, comp, 2000);
  in.raw_averages = block_averages(t, raw, 10);
  in.compensated_averages = block_averages(t, comp, 10);
  in.temperatures.push_back({"T̂ from the resonance frequency", block_averages(t, temp, 10)});
  in.tau_s = 10;
  return in;
}

}  // namespace

TEST(TimeSeriesFigure, TheCompensatedAveragesHaveTheirOwnAxisAndFillAThirdOfIt) {
  const TimeSeriesFigureInput in = paper_like_run();
  const Figure f = time_series_figure(in);
  // The compensated panel's y range, and the τ-averages it shows.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(f.body, m, std::regex(R"(set yrange \[([-0-9.e+]+):([-0-9.e+]+)\]  # compensated panel\n(plot [^\n]*))")))
      << "no compensated panel in:\n" << f.body;
  const double lo = std::stod(m[1]), hi = std::stod(m[2]);
  EXPECT_NE(m[3].str().find("run_comp_avg.dat"), std::string::npos) << m[3];
  const auto& y = in.compensated_averages.y;
  const auto [min, max] = std::minmax_element(y.begin(), y.end());
  ASSERT_GT(hi, lo);
  EXPECT_LE(hi, 10.0) << "the compensated panel is not on the raw rate's scale";
  EXPECT_GE((*max - *min) / (hi - lo), 1.0 / 3.0) << "spread " << *max - *min << " on an axis of " << hi - lo;
  EXPECT_LE(lo, *min);
  EXPECT_GE(hi, *max);
  const std::string svg = render_one(f);
  EXPECT_TRUE(has(svg, "Compensated (°/h)"));
  EXPECT_TRUE(keyed(svg, "compensated, τ = 10 s averages (own scale)"));
}

// Keys sit where no title, axis label or tic label is (approximate text
// boxes from the SVG's text positions, font size and length).
TEST(FigureKeys, NeverCoverALabelInAnyFigureKind) {
  using resotherm::test::key_label_overlaps;
  using resotherm::test::svg_text_boxes;
  std::vector<Figure> figures;
  {
    ThermometerFigureInput in{0.0536, 3837.47, {}, {}, {}, {}};
    for (int t = -10; t <= 50; t += 10) {
      in.plateau_temp_c.push_back(t);
      in.plateau_freq_hz.push_back(3837.47 + 0.0536 * t);
      in.log_temp_c.push_back(t + 0.3);
      in.log_freq_hz.push_back(3837.47 + 0.0536 * t + 0.001);
    }
    figures.push_back(thermometer_figure(in));
    BiasFigureInput b;
    b.coefficients = {1469.5, -36.92, -0.25};
    b.range_min_c = -10;
    b.range_max_c = 50;
    b.plateau_temp_c = in.plateau_temp_c;
    for (double t : b.plateau_temp_c) b.plateau_bias.push_back(1469.5 - 36.92 * t - 0.25 * t * t);
    b.log_temp_c = b.plateau_temp_c;
    b.log_bias = b.plateau_bias;
    figures.push_back(bias_figure(b));
  }
  figures.push_back(time_series_figure(paper_like_run()));
  {
    // The demo's Allan figure: two curves with bands and four slope lines.
    DeviationFigureInput in;
    std::vector<double> tau, dev, lo, hi;
    for (double t = 1; t <= 4096; t *= 2) {
      tau.push_back(t);
      dev.push_back(5 / std::sqrt(t) + 0.01 * t);
      lo.push_back(0.9 * dev.back());
      hi.push_back(1.1 * dev.back());
    }
    in.curves.push_back({"before compensation", tau, dev, lo, hi});
    in.curves.push_back({"after compensation", tau, dev, lo, hi});
    in.slopes.push_back({"after: N, slope −1/2 (read at τ = 1 s)", {1, 64}, {5, 5 / 8.0}, 1.0, 5.0});
    in.slopes.push_back({"after: B, flat floor 0.664·B", {64, 512}, {0.5, 0.5}, 0, 0});
    in.slopes.push_back({"after: K, slope +1/2 (read at τ = 3 s)", {512, 4096}, {1, 2.8}, 0, 0});
    in.slopes.push_back({"after: R, slope +1", {1024, 4096}, {10, 40}, 0, 0});
    figures.push_back(deviation_figure(in));
    Series a{{0, 3600, 7200}, {1, 2, 3}}, c{{0, 3600, 7200}, {2, 3, 1}}, ideal{{0, 3600, 7200}, {1, 1, 1}};
    figures.push_back(comparison_figure({{{"sensorless (resonance frequency)", a}, {"case sensor", c},
                                          {"ideal (true bias removed)", ideal}},
                                         2, 10.0, "°/h"}));
  }
  for (const auto& f : figures) {
    const std::string svg = render_one(f);
    const auto boxes = svg_text_boxes(svg);
    const auto keys = std::count_if(boxes.begin(), boxes.end(), [](const auto& b) { return b.in_key; });
    EXPECT_GE(keys, 2) << f.name << ": key entries not found in the SVG";
    EXPECT_GE(boxes.size() - keys, 4u) << f.name << ": axis labels not found in the SVG";
    for (const auto& hit : key_label_overlaps(svg)) ADD_FAILURE() << f.name << ": " << hit;
    for (const auto& b : boxes)
      EXPECT_TRUE(b.x0 >= 0 && b.x1 <= f.width_px && b.y0 >= 0 && b.y1 <= f.height_px)
          << f.name << ": '" << b.text << "' outside the canvas";
  }
}
