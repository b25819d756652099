#include "resotherm/report/figures.hpp"

#include "resotherm/core/polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "resotherm/error.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::report {

namespace {

// Colours that stay distinct in print and for most colour-blind readers.
constexpr const char* colour_raw = "#d62728";        // before compensation
constexpr const char* colour_raw_band = "#f4a6a6";
constexpr const char* colour_comp = "#1f5fa8";       // after
constexpr const char* colour_comp_band = "#9ec3e6";
constexpr const char* colour_points = "#d62728";
constexpr const char* colour_log = "#8fb8de";
const std::vector<std::string> palette = {"#1f5fa8", "#e07b00", "#2ca02c", "#9467bd", "#8c564b", "#d62728"};

std::string num(double v) { return io::format_number(v); }
std::string short_num(double v, int digits = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
std::string q(const std::string& s) { return gnuplot_quote(s); }

std::string preamble(const FigureLayout& layout) {
  return "set grid xtics ytics lc rgb '#d9d9d9' lw 1 dt 1\n"
         "set key box opaque samplen 2 spacing 1.1 font '," + std::to_string(layout.key_font_pt) + "'\n"
         "set border lw 1\n"
         "set tics out nomirror\n";
}

// The figure's canvas and font from its layout.
void apply(Figure& fig, const FigureLayout& layout) {
  fig.width_px = layout.width_px;
  fig.font = layout.font;
}

// Left and right margins in pixels (tic labels and the y label need the same
// pixels at any width), as screen fractions.
std::string side_margins(const FigureLayout& layout) {
  const double left_px = layout.narrow() ? 84.0 : 104.0, right_px = 24.0;
  const double w = layout.width_px;
  // Narrow: the y label nearer the tic labels, or it starts left of the canvas.
  return "set lmargin at screen " + io::format_number(std::round(left_px / w * 1000) / 1000) +
         "\nset rmargin at screen " + io::format_number(std::round((1.0 - right_px / w) * 1000) / 1000) + "\n" +
         (layout.narrow() ? "set ylabel offset 1.5,0\n" : "");
}

// Key rows' height in pixels at the layout's key font.
double key_row_px(const FigureLayout& layout) { return 2.0 * layout.key_font_pt; }

// Room above the curves for a key of `entries` rows inside the top of a
// panel of `panel_px` pixels, so the key never hides data.
std::string key_headroom(std::size_t entries, double panel_px, double row_px = 22.0) {
  const double key_px = row_px * static_cast<double>(entries) + 12.0;
  const double fraction = std::min(1.5, key_px / std::max(panel_px - key_px, 60.0));
  return "set offsets graph 0, graph 0, graph " + io::format_number(std::round(fraction * 100.0) / 100.0) +
         ", graph 0\n";
}

std::string join_plot(const std::vector<std::string>& clauses) {
  std::string s = "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) s += (i ? ", \\\n     " : "") + clauses[i];
  return s + "\n";
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const std::vector<double>& v) {
    for (double x : v) add(x);
  }
  bool empty() const { return !(lo <= hi); }
  // Padded by a fraction of the span (or ±1 around a single value).
  std::string gnuplot(double pad = 0.04) const {
    if (empty()) return "[*:*]";
    const double span = hi > lo ? hi - lo : std::max(1.0, std::abs(lo) * 0.01);
    return "[" + num(lo - pad * span) + ":" + num(hi + pad * span) + "]";
  }
};

// Two panels sharing x: a main plot above, its residuals below.
constexpr const char* upper_panel = "set tmargin at screen 0.93\nset bmargin at screen 0.45\n";
constexpr const char* lower_panel = "set tmargin at screen 0.38\nset bmargin at screen 0.13\n";

std::string polynomial_function(const std::vector<double>& c) {
  // Horner form in gnuplot: c0 + x*(c1 + x*(c2 + ...)), full precision.
  if (c.empty()) return "q(x) = 0\n";
  std::string expr = num(c.back());
  for (std::size_t i = c.size() - 1; i-- > 0;) expr = num(c[i]) + " + x*(" + expr + ")";
  return "q(x) = " + expr + "\n";
}

double polynomial(const std::vector<double>& c, double x) { return core::evaluate_polynomial(c.data(), c.size(), x); }

void require_same(std::size_t a, std::size_t b, const char* what) {
  if (a != b) throw DataError(std::string(what) + ": vectors differ in length");
}

// The chamber log and the plateau means as data sets "log" and "plateaus"
// (each only if it has points), with a third column: residual(x, y).
template <class Residual>
void add_log_and_plateaus(Figure& fig, const std::vector<std::string>& columns, const std::vector<double>& log_x,
                          const std::vector<double>& log_y, const std::vector<double>& plateau_x,
                          const std::vector<double>& plateau_y, Residual residual) {
  auto add = [&](const char* set, const std::vector<double>& x, const std::vector<double>& y) {
    if (x.empty()) return;
    std::vector<double> r(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) r[i] = residual(x[i], y[i]);
    fig.data.push_back({set, columns, {x, y, std::move(r)}});
  };
  add("log", log_x, log_y);
  add("plateaus", plateau_x, plateau_y);
}

}  // namespace

FigureLayout narrow_layout() { return FigureLayout{420, "sans,13", 12}; }

TimeAxis choose_time_axis(double span_s) {
  if (span_s > 3.0 * 3600.0) return {3600.0, "h"};
  if (span_s > 3.0 * 60.0) return {60.0, "min"};
  return {1.0, "s"};
}

Figure thermometer_figure(const ThermometerFigureInput& in, const FigureLayout& layout) {
  require_same(in.plateau_temp_c.size(), in.plateau_freq_hz.size(), "thermometer_figure plateaus");
  require_same(in.log_temp_c.size(), in.log_freq_hz.size(), "thermometer_figure log");
  Figure fig;
  fig.name = "thermometer";
  apply(fig, layout);
  fig.caption = "Resonance frequency against chamber temperature, the fitted thermometer f = k·T + f0 "
                "(seed paper eq. (13)) and its residuals.";
  if (!in.x_note.empty()) fig.caption += " " + in.x_note;
  fig.height_px = layout.narrow() ? 680 : 560;  // narrow: room for the residual tic labels
  add_log_and_plateaus(fig, {"temp_c", "freq_hz", "residual_mhz"}, in.log_temp_c, in.log_freq_hz, in.plateau_temp_c,
                       in.plateau_freq_hz,
                       [&](double t, double f) { return (f - (in.k_hz_per_c * t + in.f0_hz)) * 1e3; });
  const bool have_log = !in.log_temp_c.empty();
  const bool have_plateaus = !in.plateau_temp_c.empty();
  Range x;
  x.add(in.log_temp_c);
  x.add(in.plateau_temp_c);
  if (x.empty()) throw DataError("thermometer_figure: no data");

  const std::string log_file = q(data_file_name(fig.name, "log"));
  const std::string plateau_file = q(data_file_name(fig.name, "plateaus"));
  std::string s = preamble(layout);
  s += "k = " + num(in.k_hz_per_c) + "   # Hz/°C\nf0 = " + num(in.f0_hz) + "   # Hz\nfit(x) = k*x + f0\n";
  s += "set xrange " + x.gnuplot() + "\n";
  s += "set multiplot\n";
  s += side_margins(layout) + upper_panel;
  // Narrow: fewer digits, or the title runs off the canvas.
  s += "set title " + q((layout.narrow() ? "f = " + short_num(in.k_hz_per_c, 4) + " Hz/°C · T + " + short_num(in.f0_hz, 7)
                                         : "Thermometer: f = " + short_num(in.k_hz_per_c) + " Hz/°C · T + " +
                                               short_num(in.f0_hz, 9)) +
                        " Hz") +
       "\n";
  s += "set ylabel 'Frequency f (Hz)'\nset format x ''\nset key top left\n";
  std::vector<std::string> top;
  if (have_log)
    top.push_back(log_file + " using 1:2 with points pt 7 ps 0.45 lc rgb '" + colour_log + "' title 'chamber log'");
  if (have_plateaus)
    top.push_back(plateau_file + " using 1:2 with points pt 7 ps 1.2 lc rgb '" + colour_points +
                  "' title 'plateau means'");
  top.push_back("fit(x) with lines lw 2 lc rgb 'black' title 'fit f = k·T + f0'");
  s += key_headroom(top.size(), 0.48 * fig.height_px, key_row_px(layout)) + join_plot(top);
  s += "unset title\n";
  s += lower_panel;
  s += "set format x '%g'\nset xlabel " + q(in.x_label.empty() ? "Chamber temperature T (°C)" : in.x_label) +
       "\nset ylabel 'Residual (mHz)'\n";
  if (have_plateaus) {
    // The residuals of the fit are those of the plateaus: scaled to them (the
    // log's transients, far larger, are clipped).
    double worst = 0.0;
    for (double r : fig.data.back().values[2]) worst = std::max(worst, std::abs(r));
    const double half = std::max(1.0, 1.6 * worst);
    s += "set yrange [" + num(-half) + ":" + num(half) + "]\n";
  }
  s += "unset key\nset offsets 0, 0, 0, 0\n";
  std::vector<std::string> bottom;
  if (have_log)
    bottom.push_back(log_file + " using 1:3 with points pt 7 ps 0.25 lc rgb '" + colour_log + "' notitle");
  if (have_plateaus)
    bottom.push_back(plateau_file + " using 1:3 with points pt 7 ps 1.2 lc rgb '" + colour_points + "' notitle");
  bottom.push_back("0 with lines lw 1 lc rgb 'black' notitle");
  s += join_plot(bottom);
  s += "unset multiplot\n";
  fig.body = s;
  return fig;
}

Figure bias_figure(const BiasFigureInput& in, const FigureLayout& layout) {
  require_same(in.plateau_temp_c.size(), in.plateau_bias.size(), "bias_figure plateaus");
  require_same(in.log_temp_c.size(), in.log_bias.size(), "bias_figure log");
  Figure fig;
  fig.name = "bias";
  apply(fig, layout);
  const std::string x_label = in.x_label.empty() ? "T̂ = (f − f0)/k (°C)" : in.x_label;
  fig.caption = in.x_label.empty()
                    ? "Bias against the temperature the frequency implies, T̂ = (f − f0)/k, with the fitted "
                      "polynomial q(T̂) (seed paper eq. (12) form), its residuals and the calibrated range."
                    : "Bias against " + x_label + " with the fitted polynomial q, its residuals and the calibrated range.";
  const bool directions = !in.log_direction.empty() && in.log_direction.size() == in.log_temp_c.size();
  const std::size_t n_coef = in.coefficients.size();
  const bool band = n_coef > 0 && in.covariance.size() == n_coef &&
                    std::all_of(in.covariance.begin(), in.covariance.end(), [&](const auto& r) { return r.size() == n_coef; });
  if (directions) fig.caption += " Heating and cooling parts of the ramp are coloured apart.";
  if (!in.caption_note.empty()) fig.caption += " " + in.caption_note;
  if (band)
    fig.caption += " The band is q's 1σ prediction band: the coefficients' covariance" +
                   std::string(std::isfinite(in.residual_sd) ? " and the residual SD of the points" : "") + ".";
  fig.height_px = layout.narrow() ? 680 : 560;  // narrow: room for the residual tic labels
  add_log_and_plateaus(fig, {"temp_hat_c", "bias", "residual"}, in.log_temp_c, in.log_bias, in.plateau_temp_c,
                       in.plateau_bias, [&](double t, double b) { return b - polynomial(in.coefficients, t); });
  if (directions && !fig.data.empty() && fig.data.front().name == "log") {
    fig.data.front().columns.push_back("direction");
    fig.data.front().values.push_back(in.log_direction);
  }
  const bool have_log = !in.log_temp_c.empty();
  const bool have_plateaus = !in.plateau_temp_c.empty();
  Range x;
  x.add(in.log_temp_c);
  x.add(in.plateau_temp_c);
  const bool have_range = in.range_max_c > in.range_min_c;
  if (have_range) {
    x.add(in.range_min_c);
    x.add(in.range_max_c);
  }
  if (x.empty()) throw DataError("bias_figure: no data");
  if (band) {
    // σ_q(x)² = vᵀ C v with v = (1, x, x², …), plus the residual variance.
    std::vector<double> bx, lo, hi;
    const double s2 = std::isfinite(in.residual_sd) ? in.residual_sd * in.residual_sd : 0.0;
    for (int i = 0; i <= 200; ++i) {
      const double t = x.lo + (x.hi - x.lo) * i / 200.0;
      std::vector<double> v(n_coef, 1.0);
      for (std::size_t k = 1; k < n_coef; ++k) v[k] = v[k - 1] * t;
      double var = s2;
      for (std::size_t a = 0; a < n_coef; ++a)
        for (std::size_t b = 0; b < n_coef; ++b) var += v[a] * in.covariance[a][b] * v[b];
      const double qv = polynomial(in.coefficients, t), sd = std::sqrt(std::max(0.0, var));
      bx.push_back(t);
      lo.push_back(qv - sd);
      hi.push_back(qv + sd);
    }
    fig.data.push_back({"band", {"temp_hat_c", "q_minus_1sigma", "q_plus_1sigma"}, {bx, lo, hi}});
  }

  const std::string unit = in.rate_unit;
  const std::string log_file = q(data_file_name(fig.name, "log"));
  const std::string plateau_file = q(data_file_name(fig.name, "plateaus"));
  std::string s = preamble(layout);
  s += "# q(T̂) in " + gnuplot_line(unit) + ", ascending plain powers of T̂ (°C)\n" + polynomial_function(in.coefficients);
  s += "set xrange " + x.gnuplot() + "\nset samples 400\n";
  if (have_range)
    s += "set object 1 rectangle from " + num(in.range_min_c) + ", graph 0 to " + num(in.range_max_c) +
         ", graph 1 behind fillcolor rgb '#e8f3e8' fillstyle solid 1.0 noborder\n";
  s += "set multiplot\n";
  s += side_margins(layout) + upper_panel;
  s += "set title " + q("Bias model: polynomial of order " + std::to_string(in.coefficients.size() - 1) +
                        (in.x_label.empty() ? " in T̂" : "")) + "\n";
  s += "set ylabel " + q("Bias (" + unit + ")") + "\nset format x ''\nset key top right\n";
  std::vector<std::string> top;
  if (have_range) top.push_back("keyentry with boxes fillstyle solid 1.0 fillcolor rgb '#c9e4c9' title 'calibrated range'");
  if (band)
    top.push_back(q(data_file_name(fig.name, "band")) +
                  " using 1:2:3 with filledcurves fillcolor rgb '#bbbbbb' fillstyle transparent solid 0.5 noborder "
                  "title 'q ± 1σ prediction'");
  if (have_log && directions) {
    top.push_back(log_file + " using 1:($4 > 0 ? $2 : 1/0) with points pt 7 ps 0.45 lc rgb '#e07b00' title 'heating (τ-averaged)'");
    top.push_back(log_file + " using 1:($4 < 0 ? $2 : 1/0) with points pt 7 ps 0.45 lc rgb '#1f5fa8' title 'cooling (τ-averaged)'");
    if (std::find(in.log_direction.begin(), in.log_direction.end(), 0.0) != in.log_direction.end())
      top.push_back(log_file + " using 1:($4 == 0 ? $2 : 1/0) with points pt 7 ps 0.45 lc rgb '#9a9a9a' title 'soak (τ-averaged)'");
  } else if (have_log) {
    top.push_back(log_file + " using 1:2 with points pt 7 ps 0.45 lc rgb '" + colour_log + "' title 'chamber log (τ-averaged)'");
  }
  if (have_plateaus)
    top.push_back(plateau_file + " using 1:2 with points pt 7 ps 1.2 lc rgb '" + colour_points +
                  "' title 'plateau means'");
  top.push_back(std::string("q(x) with lines lw 2 lc rgb 'black' title ") + (in.x_label.empty() ? "'fit q(T̂)'" : "'fit q'"));
  s += key_headroom(top.size(), 0.48 * fig.height_px, key_row_px(layout)) + join_plot(top);
  s += "unset title\n";
  s += lower_panel;
  s += "set format x '%g'\nset xlabel " + q(x_label) + "\nset ylabel " + q("Residual (" + unit + ")") + "\n";
  s += "unset key\nset offsets 0, 0, 0, 0\n";
  std::vector<std::string> bottom;
  if (have_log)
    bottom.push_back(log_file + " using 1:3 with points pt 7 ps 0.25 lc rgb '" + colour_log + "' notitle");
  if (have_plateaus)
    bottom.push_back(plateau_file + " using 1:3 with points pt 7 ps 1.2 lc rgb '" + colour_points + "' notitle");
  bottom.push_back("0 with lines lw 1 lc rgb 'black' notitle");
  s += join_plot(bottom);
  s += "unset multiplot\n";
  fig.body = s;
  return fig;
}

namespace {

std::vector<double> scaled(const std::vector<double>& v, double divisor) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] / divisor;
  return out;
}

std::string tau_text(double tau_s) { return num(tau_s) + " s"; }

}  // namespace

Figure time_series_figure(const TimeSeriesFigureInput& in, const FigureLayout& layout) {
  Figure fig;
  fig.name = "run";
  apply(fig, layout);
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

namespace {

// Whole decades around the data, so log axes always carry labelled tics.
std::string decade_range(const Range& r) {
  if (r.empty() || r.lo <= 0.0) return "[*:*]";
  const double lo = std::pow(10.0, std::floor(std::log10(r.lo)));
  double hi = std::pow(10.0, std::ceil(std::log10(r.hi)));
  if (hi <= lo) hi = lo * 10.0;
  return "[" + num(lo) + ":" + num(hi) + "]";
}

}  // namespace

Figure deviation_figure(const DeviationFigureInput& in, const FigureLayout& layout) {
  Figure fig;
  fig.name = "adev";
  apply(fig, layout);
  fig.caption = "The " + in.statistic + " before and after compensation with confidence bands, and the noise "
                "parameters where they were read (IEEE Std 952 Annex C).";
  Range x, y;
  std::vector<std::string> bands, lines, slopes;
  for (std::size_t i = 0; i < in.curves.size(); ++i) {
    const auto& c = in.curves[i];
    require_same(c.tau_s.size(), c.deviation.size(), "deviation_figure curve");
    if (c.tau_s.empty()) continue;
    const bool band = c.lower.size() == c.tau_s.size() && c.upper.size() == c.tau_s.size();
    const std::string name = "curve" + std::to_string(i + 1);
    std::vector<double> lo = band ? c.lower : c.deviation;
    std::vector<double> hi = band ? c.upper : c.deviation;
    fig.data.push_back({name, {"tau_s", "deviation", "lower", "upper"}, {c.tau_s, c.deviation, lo, hi}});
    x.add(c.tau_s);
    for (double v : c.deviation) if (v > 0) y.add(v);
    for (double v : lo) if (v > 0) y.add(v);
    for (double v : hi) if (v > 0) y.add(v);
    const std::string colour = i == 0 ? colour_raw : (i == 1 ? colour_comp : palette[(i + 1) % palette.size()]);
    const std::string band_colour = i == 0 ? colour_raw_band : (i == 1 ? colour_comp_band : colour);
    const std::string file = q(data_file_name(fig.name, name));
    if (band)
      bands.push_back(file + " using 1:3:4 with filledcurves fillcolor rgb '" + band_colour +
                      "' fillstyle transparent solid 0.45 noborder title " + q(c.label + ", 68 % confidence"));
    lines.push_back(file + " using 1:2 with linespoints lw 2 pt 7 ps 0.6 lc rgb '" + colour + "' title " + q(c.label));
  }
  if (lines.empty()) throw DataError("deviation_figure: no curves");
  for (std::size_t i = 0; i < in.slopes.size(); ++i) {
    const auto& sl = in.slopes[i];
    require_same(sl.tau_s.size(), sl.deviation.size(), "deviation_figure slope");
    if (sl.tau_s.empty()) continue;
    const std::string name = "slope" + std::to_string(i + 1);
    fig.data.push_back({name, {"tau_s", "deviation"}, {sl.tau_s, sl.deviation}});
    for (double v : sl.deviation) if (v > 0) y.add(v);
    const std::string colour = palette[(i + 2) % palette.size()];
    slopes.push_back(q(data_file_name(fig.name, name)) + " using 1:2 with lines lw 2 dt 2 lc rgb '" + colour +
                     "' title " + q(sl.label));
    if (sl.mark_tau_s > 0.0) {
      const std::string mark = name + "_mark";
      fig.data.push_back({mark, {"tau_s", "deviation"}, {{sl.mark_tau_s}, {sl.mark_deviation}}});
      slopes.push_back(q(data_file_name(fig.name, mark)) + " using 1:2 with points pt 6 ps 2 lw 2 lc rgb '" + colour +
                       "' notitle");
    }
  }
  std::string s = preamble(layout);
  s += "set logscale xy\nset xrange " + decade_range(x) + "\nset yrange " + decade_range(y) + "\n";
  s += "set format x '10^{%L}'\nset format y '10^{%L}'\nset mxtics 10\nset mytics 10\n";
  s += "set grid noxtics nomxtics noytics nomytics\nset grid xtics ytics lc rgb '#cccccc' lw 1 dt 1\n";
  s += "set lmargin 11\nset rmargin 4\n";
  s += "set title " + q("Stability: " + in.statistic) + "\n";
  // Below the axes (curves run to every corner of a deviation plot), two
  // entries a row (before | after), placed at fixed pixels under the x
  // label so that neither covers the other: key rows of ~18 px, the tic
  // labels and the x label ~62 px above the key.
  s += "set xlabel 'Averaging time τ (s)'\nset ylabel " + q("σ(τ) (" + in.rate_unit + ")") + "\n";
  std::vector<std::string> all = bands;
  all.insert(all.end(), lines.begin(), lines.end());
  all.insert(all.end(), slopes.begin(), slopes.end());
  std::size_t entries = 0;
  for (const auto& clause : all) entries += clause.find(" notitle") == std::string::npos;
  // Narrow: one entry a row (two would not fit side by side).
  const std::size_t cols = layout.narrow() ? 1 : 2;
  const std::size_t rows = std::max<std::size_t>(1, (entries + cols - 1) / cols);
  const double key_px = (layout.narrow() ? 20.0 : 18.5) * static_cast<double>(rows) + 10.0;
  const double key_bottom_px = 12.0, plot_bottom_px = key_bottom_px + key_px + 62.0;
  fig.height_px = static_cast<int>(std::lround(450.0 + plot_bottom_px));
  const double h = fig.height_px;
  s += "set bmargin at screen " + num(std::round(plot_bottom_px / h * 1000) / 1000) + "\n";
  s += "set key at screen 0.5, screen " + num(std::round((key_bottom_px + key_px / 2) / h * 1000) / 1000) +
       " center center horizontal maxcols " + std::to_string(cols) + " maxrows " + std::to_string(rows) + (layout.narrow() ? " Left reverse width 3\n" : " width -4\n");
  s += join_plot(all);
  fig.body = s;
  return fig;
}

Figure scale_factor_figure(const ScaleFactorFigureInput& in, const FigureLayout& layout) {
  if (in.coefficients_ppm.empty() || !(in.range_max > in.range_min))
    throw DataError("scale_factor_figure: no coefficients or no range");
  Figure fig;
  fig.name = "scale_factor";
  apply(fig, layout);
  fig.caption = "Scale-factor error SF − 1 (ppm) against temperature over the calibrated range, with a 1σ band "
                "from the coefficients' standard errors (taken as independent).";
  fig.height_px = layout.narrow() ? 480 : 420;
  const bool band = in.std_errors_ppm.size() == in.coefficients_ppm.size();
  std::vector<double> x, y, lo, hi;
  for (int i = 0; i <= 200; ++i) {
    const double t = in.range_min + (in.range_max - in.range_min) * i / 200.0;
    double v = 0.0, var = 0.0, p = 1.0;
    for (std::size_t k = 0; k < in.coefficients_ppm.size(); ++k, p *= t) {
      v += in.coefficients_ppm[k] * p;
      if (band) var += in.std_errors_ppm[k] * in.std_errors_ppm[k] * p * p;
    }
    x.push_back(t);
    y.push_back(v);
    lo.push_back(v - std::sqrt(var));
    hi.push_back(v + std::sqrt(var));
  }
  fig.data.push_back({"curve", {"temp_c", "sf_minus_1_ppm", "minus_1sigma", "plus_1sigma"}, {x, y, lo, hi}});
  const std::string file = q(data_file_name(fig.name, "curve"));
  std::vector<std::string> clauses;
  if (band)
    clauses.push_back(file + " using 1:3:4 with filledcurves fillcolor rgb '" + std::string(colour_comp_band) +
                      "' fillstyle transparent solid 0.55 noborder title '±1σ'");
  clauses.push_back(file + " using 1:2 with lines lw 2 lc rgb '" + std::string(colour_comp) + "' title 'SF − 1'");
  std::string s = preamble(layout);
  s += side_margins(layout);
  s += "set xrange [" + num(in.range_min) + ":" + num(in.range_max) + "]\n";
  s += "set title 'Scale factor against temperature'\n";
  s += "set xlabel " + q(in.x_label) + "\nset ylabel 'SF − 1 (ppm)'\nset key top left\n";
  s += key_headroom(clauses.size(), 0.75 * fig.height_px, key_row_px(layout)) + join_plot(clauses);
  fig.body = s;
  return fig;
}

Figure spectrum_figure(const SpectrumFigureInput& in, const FigureLayout& layout) {
  Figure fig;
  fig.name = "psd";
  apply(fig, layout);
  fig.caption = "Noise density √(S/2) of each axis from its Welch spectrum S, and the white-noise density N "
                "(dashed) at which white rate noise sits.";
  Range x, y;
  std::vector<std::string> curves, levels;
  for (std::size_t i = 0; i < in.curves.size(); ++i) {
    const auto& c = in.curves[i];
    require_same(c.frequency_hz.size(), c.psd.size(), "spectrum_figure curve");
    std::vector<double> f, d;
    for (std::size_t k = 0; k < c.frequency_hz.size(); ++k)
      if (c.frequency_hz[k] > 0.0 && c.psd[k] > 0.0) {
        f.push_back(c.frequency_hz[k]);
        d.push_back(std::sqrt(c.psd[k] / 2.0));
      }
    if (f.empty()) continue;
    const std::string name = "curve" + std::to_string(i + 1);
    fig.data.push_back({name, {"frequency_hz", "density"}, {f, d}});
    x.add(f);
    y.add(d);
    const std::string colour = palette[i % palette.size()];
    curves.push_back(q(data_file_name(fig.name, name)) + " using 1:2 with lines lw 1.5 lc rgb '" + colour +
                     "' title " + q(c.label));
    if (std::isfinite(c.level) && c.level > 0.0) {
      const std::string level = name + "_level";
      fig.data.push_back({level, {"frequency_hz", "density"}, {{f.front(), f.back()}, {c.level, c.level}}});
      y.add(c.level);
      // Darker than the curve, so the level stays visible across it.
      levels.push_back(q(data_file_name(fig.name, level)) + " using 1:2 with lines lw 2.5 dt 2 lc rgb '" +
                       std::string(i == 0 ? "#000000" : colour) + "' title " + q(c.level_label));
    }
  }
  if (curves.empty()) throw DataError("spectrum_figure: no curves");
  std::vector<std::string> all = curves;
  all.insert(all.end(), levels.begin(), levels.end());
  std::string s = preamble(layout);
  s += "set logscale xy\nset xrange " + decade_range(x) + "\nset yrange " + decade_range(y) + "\n";
  s += "set format x '10^{%L}'\nset format y '10^{%L}'\nset mxtics 10\nset mytics 10\n";
  s += "set lmargin 11\nset rmargin 4\n";
  s += "set title 'Noise spectrum (Welch)'\n";
  s += "set xlabel 'Frequency (Hz)'\nset ylabel " + q("√(S/2) (" + in.rate_unit + "/√Hz)") + "\n";
  // The key below the axes at fixed pixels, as in deviation_figure: the
  // spectra fill the plot's width, and the x label keeps ~62 px of its own.
  const std::size_t cols = layout.narrow() ? 1 : 2;
  const std::size_t rows = std::max<std::size_t>(1, (all.size() + cols - 1) / cols);
  const double key_px = (layout.narrow() ? 20.0 : 18.5) * static_cast<double>(rows) + 10.0;
  const double key_bottom_px = 12.0, plot_bottom_px = key_bottom_px + key_px + 62.0;
  fig.height_px = static_cast<int>(std::lround(450.0 + plot_bottom_px));
  const double h = fig.height_px;
  s += "set bmargin at screen " + num(std::round(plot_bottom_px / h * 1000) / 1000) + "\n";
  s += "set key at screen 0.5, screen " + num(std::round((key_bottom_px + key_px / 2) / h * 1000) / 1000) +
       " center center vertical maxcols " + std::to_string(cols) + " maxrows " + std::to_string(rows) +
       (layout.narrow() ? " Left reverse width 3\n" : " width -4\n");
  s += join_plot(all);
  fig.body = s;
  return fig;
}

Figure dynamic_deviation_figure(const DynamicDeviationFigureInput& in, const FigureLayout& layout) {
  if (in.t_centre_s.empty() || in.tau_s.empty()) throw DataError("dynamic_deviation_figure: no windows");
  require_same(in.deviation.size(), in.t_centre_s.size(), "dynamic_deviation_figure windows");
  Figure fig;
  fig.name = "dynamic_adev";
  apply(fig, layout);
  fig.caption = "Dynamic " + in.statistic + " σ(τ, t) of sliding windows (Galleani & Tavella 2009): a stationary "
                "record gives the same colour along t at every τ.";
  const TimeAxis axis = choose_time_axis(in.t_centre_s.back() - in.t_centre_s.front());
  // One row per cell: gnuplot's image reads the grid from the order (τ fastest).
  std::vector<double> t, log_tau, dev;
  Range r, ly;
  for (std::size_t w = 0; w < in.t_centre_s.size(); ++w) {
    require_same(in.deviation[w].size(), in.tau_s.size(), "dynamic_deviation_figure window");
    for (std::size_t k = 0; k < in.tau_s.size(); ++k) {
      t.push_back(in.t_centre_s[w] / axis.divisor);
      log_tau.push_back(std::log10(in.tau_s[k]));
      dev.push_back(in.deviation[w][k]);
      if (in.deviation[w][k] > 0.0) r.add(in.deviation[w][k]);
    }
  }
  ly.add(log_tau);
  fig.data.push_back({"cells", {"t_" + axis.unit, "log10_tau_s", "deviation"}, {t, log_tau, dev}});
  std::string s = preamble(layout);
  s += "unset key\nset grid noxtics noytics\nset tics out\n";
  // Cells are one octave tall: the y range reaches half an octave past the ends.
  const double half = std::log10(2.0) / 2.0;
  s += "set yrange [" + num(ly.lo - half) + ":" + num(ly.hi + half) + "]\n";
  if (in.t_centre_s.size() > 1) {
    const double half_t = (t.back() - t.front()) / static_cast<double>(in.t_centre_s.size() - 1) / 2.0;
    s += "set xrange [" + num(t.front() - half_t) + ":" + num(t.back() + half_t) + "]\n";
  }
  // τ tics at the decades (and 2, 5 between) on the log10 axis.
  std::string tics;
  for (int e = static_cast<int>(std::floor(ly.lo - half)); e <= static_cast<int>(std::ceil(ly.hi + half)); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = e + std::log10(m);
      if (v < ly.lo - half || v > ly.hi + half) continue;
      tics += (tics.empty() ? "" : ", ") + q(short_num(m * std::pow(10.0, e))) + " " + num(v);
    }
  s += "set ytics (" + tics + ")\n";
  if (!r.empty()) s += "set logscale cb\nset cbrange [" + num(r.lo) + ":" + num(r.hi > r.lo ? r.hi : r.lo * 1.01) + "]\n";
  s += "set format cb '%.2g'\n";
  // Viridis' ends and middle: ordered in lightness, readable in grey and by most colour-blind readers.
  s += "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21908d', 0.75 '#5dc963', 1 '#fde725')\n";
  s += "set title " + q("Dynamic " + in.statistic) + "\n";
  s += "set xlabel " + q("Window centre t (" + axis.unit + ")") + "\nset ylabel 'Averaging time τ (s)'\n";
  s += "set cblabel " + q("σ(τ, t) (" + in.rate_unit + ")") + "\n";
  s += "set lmargin 11\nset rmargin 14\n";
  s += "plot " + q(data_file_name(fig.name, "cells")) + " using 1:2:3 with image\n";
  fig.body = s;
  return fig;
}

Figure comparison_figure(const ComparisonFigureInput& in, const FigureLayout& layout) {
  Figure fig;
  fig.name = "comparison";
  apply(fig, layout);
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
