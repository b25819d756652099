// A run's figures over time: before and after compensation, and the
// compensations by temperature source side by side.
#include "resotherm/report/figures.hpp"
#include "resotherm/error.hpp"

#include <algorithm>
#include <cmath>

#include "figure_style.hpp"

namespace resotherm::report {

using namespace figure_style;

Figure time_series_figure(const TimeSeriesFigureInput& in, const FigureLayout& layout) {
  Figure fig = blank_figure("run", layout);
  fig.caption = "The run before and after compensation: raw samples as min/max bands, τ = " + tau_text(in.tau_s) +
                " averages as lines; in the middle, the compensated averages on their own scale; below, the "
                "temperature.";
  Range t;
  t.add(in.raw.x);
  t.add(in.compensated.x);
  t.add(in.raw_averages.x);
  for (const auto& temp : in.temperatures) t.add(temp.series.x);
  if (t.empty()) throw DataError("time_series_figure: no data");
  const TimeAxis axis = choose_time_axis(t.hi - t.lo);
  const std::string tcol = "time_" + axis.unit;
  const Range shown{t.lo / axis.divisor, t.hi / axis.divisor};
  auto band = [&](const char* name, const Envelope& e) {
    fig.data.push_back({name, {tcol, "rate_min", "rate_max"}, {scaled(e.x, axis.divisor), e.y_min, e.y_max}});
  };
  auto line = [&](const std::string& name, const std::string& col, const Series& s) {
    fig.data.push_back({name, {tcol, col}, {scaled(s.x, axis.divisor), s.y}});
  };
  std::vector<std::string> top;
  const std::string avg = "τ = " + tau_text(in.tau_s) + " averages";
  if (in.raw.size()) {
    band("raw", in.raw);
    top.push_back(q(data_file_name(fig.name, "raw")) + " using 1:2:3 with filledcurves fillcolor rgb '" +
                  colour_raw_band + "' fillstyle transparent solid 0.55 noborder title 'raw samples (min/max)'");
  }
  if (in.compensated.size()) {
    band("comp", in.compensated);
    top.push_back(q(data_file_name(fig.name, "comp")) + " using 1:2:3 with filledcurves fillcolor rgb '" +
                  colour_comp_band + "' fillstyle transparent solid 0.55 noborder title 'compensated samples (min/max)'");
  }
  if (in.raw_averages.size()) {
    line("raw_avg", "rate", in.raw_averages);
    top.push_back(q(data_file_name(fig.name, "raw_avg")) + " using 1:2 with lines lw 2 lc rgb '" + colour_raw +
                  "' title " + q("raw, " + avg));
  }
  if (in.compensated_averages.size()) {
    line("comp_avg", "rate_comp", in.compensated_averages);
    top.push_back(q(data_file_name(fig.name, "comp_avg")) + " using 1:2 with lines lw 2 lc rgb '" + colour_comp +
                  "' title " + q("compensated, " + avg));
  }
  std::vector<std::string> bottom;
  for (std::size_t i = 0; i < in.temperatures.size(); ++i) {
    const std::string name = "temp" + std::to_string(i + 1);
    line(name, "temp_c", in.temperatures[i].series);
    // The first (T̂) drawn wide, later ones narrower and dashed on top of
    // it, so curves that coincide all stay visible.
    const std::string style = i == 0 ? "lw 4" : "lw 2 dt " + std::to_string(i + 1);
    bottom.push_back(q(data_file_name(fig.name, name)) + " using 1:2 with lines " + style + " lc rgb '" +
                     palette[(i + 1) % palette.size()] + "' title " + q(in.temperatures[i].label));
  }
  // The compensated τ-averages on their own axis, scaled to them: on the raw
  // rate's axis (hundreds of °/h) the drift left after compensation (the
  // paper's ~1 °/h) is a flat line. The sample band is left to the panel
  // above, where it fits; here it would only be clipped.
  Range comp;
  comp.add(in.compensated_averages.y);
  std::string comp_clause;
  if (!comp.empty())
    comp_clause = q(data_file_name(fig.name, "comp_avg")) + " using 1:2 with lines lw 2 lc rgb '" + colour_comp +
                  "' title " + q("compensated, " + avg + " (own scale)");
  const int panels = 1 + (comp_clause.empty() ? 0 : 1) + (bottom.empty() ? 0 : 1);
  fig.height_px = panels == 3 ? 760 : (panels == 2 ? 560 : 450);
  const std::string rate_label = q("Rate (" + in.rate_unit + ")");
  const std::string time_label = q("Time (" + axis.unit + ")");
  std::string s = preamble(layout);
  s += "set xrange " + shown.gnuplot(0.0) + "\n";
  if (panels == 1) {
    s += "set title 'Rate before and after compensation'\n";
    s += "set xlabel " + time_label + "\nset ylabel " + rate_label + "\n";
    s += "set key top right\n" + key_headroom(top.size(), 0.75 * fig.height_px, key_row_px(layout)) + join_plot(top);
    fig.body = s;
    return fig;
  }
  // Panels stacked from the top of the canvas, each `height` of it, sharing x.
  const double top_margin = 0.94, bottom_margin = 0.1, gap = panels == 3 ? 0.055 : 0.07;
  const double height = (top_margin - bottom_margin - gap * (panels - 1)) / panels;
  int panel = 0;
  // The next panel's margins; the last one carries the time labels.
  auto place = [&] {
    const double panel_top = top_margin - panel * (height + gap);
    ++panel;
    return "set tmargin at screen " + num(std::round(panel_top * 1000) / 1000) + "\nset bmargin at screen " +
           num(std::round((panel_top - height) * 1000) / 1000) + "\n" +
           (panel == panels ? "set format x '%g'\nset xlabel " + time_label + "\n"
                            : std::string("set format x ''\nunset xlabel\n"));
  };
  const double panel_px = height * fig.height_px;
  s += "set multiplot\n" + side_margins(layout);
  s += place();
  s += "set title 'Rate before and after compensation'\n";
  s += "set ylabel " + rate_label + "\nset key top right\n";
  s += key_headroom(top.size(), panel_px, key_row_px(layout)) + join_plot(top);
  s += "unset title\n";
  if (!comp_clause.empty()) {
    // τ-averages padded by a quarter of their spread each side, plus room
    // at the top for the key: the spread fills over a third of the axis.
    const double span = comp.hi > comp.lo ? comp.hi - comp.lo : std::max(1.0, std::abs(comp.lo) * 0.01);
    const double key_fraction = std::min(0.4, (key_row_px(layout) + 12.0) / panel_px);
    const double lo = comp.lo - 0.25 * span;
    const double hi = lo + 1.5 * span / (1.0 - key_fraction);
    s += place();
    s += "set ylabel " + q("Compensated (" + in.rate_unit + ")") + "\nset key top right\nset offsets 0, 0, 0, 0\n";
    s += "set yrange [" + num(lo) + ":" + num(hi) + "]  # compensated panel\n";
    s += join_plot({comp_clause});
    s += "set autoscale y\n";
  }
  if (!bottom.empty()) {
    s += place();
    s += "set ylabel 'Temperature (°C)'\nset key top right\n";
    s += key_headroom(bottom.size(), panel_px, key_row_px(layout)) + join_plot(bottom);
  }
  s += "unset multiplot\n";
  fig.body = s;
  return fig;
}

Figure comparison_figure(const ComparisonFigureInput& in, const FigureLayout& layout) {
  Figure fig = blank_figure("comparison", layout);
  fig.caption = "Compensated rate by each temperature source (τ = " + tau_text(in.tau_s) +
                " averages), and each one's difference from the ideal compensation.";
  Range t;
  for (const auto& c : in.curves) t.add(c.series.x);
  if (t.empty()) throw DataError("comparison_figure: no data");
  const TimeAxis axis = choose_time_axis(t.hi - t.lo);
  const std::string tcol = "time_" + axis.unit;
  const Range shown{t.lo / axis.divisor, t.hi / axis.divisor};
  const bool with_reference = in.reference >= 0 && static_cast<std::size_t>(in.reference) < in.curves.size();
  std::vector<std::string> top, bottom;
  for (std::size_t i = 0; i < in.curves.size(); ++i) {
    const auto& c = in.curves[i];
    require_same(c.series.x.size(), c.series.y.size(), "comparison_figure curve");
    const std::string name = "curve" + std::to_string(i + 1);
    std::vector<std::vector<double>> cols = {scaled(c.series.x, axis.divisor), c.series.y};
    std::vector<std::string> names = {tcol, "rate_comp"};
    const bool is_reference = with_reference && static_cast<int>(i) == in.reference;
    const auto& ref = with_reference ? in.curves[static_cast<std::size_t>(in.reference)].series : c.series;
    const bool diff = with_reference && !is_reference && ref.y.size() == c.series.y.size();
    if (diff) {
      std::vector<double> d(c.series.y.size());
      for (std::size_t k = 0; k < d.size(); ++k) d[k] = c.series.y[k] - ref.y[k];
      cols.push_back(std::move(d));
      names.push_back("minus_ideal");
    }
    fig.data.push_back({name, names, cols});
    const std::string colour = palette[i % palette.size()];
    const std::string file = q(data_file_name(fig.name, name));
    // The reference goes first, wide and pale, so a curve that follows it
    // closely stays visible on top.
    if (is_reference)
      top.insert(top.begin(), file + " using 1:2 with lines lw 5 lc rgb '#b8dcb0' title " + q(c.label));
    else
      top.push_back(file + " using 1:2 with lines lw 1.5 lc rgb '" + colour + "' title " + q(c.label));
    if (diff)
      bottom.push_back(file + " using 1:3 with lines lw 2 lc rgb '" + colour + "' title " + q(c.label + " − ideal"));
  }
  std::string s = preamble(layout);
  s += "set xrange " + shown.gnuplot(0.0) + "\n";
  if (bottom.empty()) {
    s += "set title 'Compensation by temperature source'\n";
    s += "set xlabel " + q("Time (" + axis.unit + ")") + "\nset ylabel " + q("Compensated rate (" + in.rate_unit + ")") +
         "\nset key top right\n" + key_headroom(top.size(), 0.75 * fig.height_px, key_row_px(layout)) + join_plot(top);
  } else {
    fig.height_px = layout.narrow() ? 720 : 560;  // narrow: room for the difference panel's tic labels
    s += "set multiplot\n";
    s += side_margins(layout) + upper_panel;
    s += "set title 'Compensation by temperature source'\n";
    s += "set ylabel " + q("Compensated rate (" + in.rate_unit + ")") + "\nset format x ''\nset key top right\n";
    s += key_headroom(top.size(), 0.48 * fig.height_px, key_row_px(layout)) + join_plot(top);
    s += "unset title\n";
    s += lower_panel;
    s += "set format x '%g'\nset xlabel " + q("Time (" + axis.unit + ")") + "\nset ylabel " +
         q("Difference (" + in.rate_unit + ")") + "\nset key top right\n";
    bottom.push_back("0 with lines lw 1 lc rgb 'black' notitle");
    s += key_headroom(bottom.size() - 1, 0.25 * fig.height_px, key_row_px(layout)) + join_plot(bottom);
    s += "unset multiplot\n";
  }
  fig.body = s;
  return fig;
}


}  // namespace resotherm::report
