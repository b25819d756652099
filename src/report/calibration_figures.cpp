// The calibration's figures: thermometer, bias, scale factor.
#include "resotherm/report/figures.hpp"
#include "resotherm/error.hpp"

#include <algorithm>
#include <cmath>

#include "figure_style.hpp"

namespace resotherm::report {

using namespace figure_style;

namespace {

// The lower panel's plot of the thermometer and bias figures: the residuals
// (column 3) of the log and of the plateaus ("" where a figure has none)
// about zero, then the end of the multiplot.
std::string residual_plot(const std::string& log_file, const std::string& plateau_file) {
  std::string s = "unset key\nset offsets 0, 0, 0, 0\n";
  std::vector<std::string> bottom;
  if (!log_file.empty())
    bottom.push_back(log_file + " using 1:3 with points pt 7 ps 0.25 lc rgb '" + colour_log + "' notitle");
  if (!plateau_file.empty())
    bottom.push_back(plateau_file + " using 1:3 with points pt 7 ps 1.2 lc rgb '" + colour_points + "' notitle");
  bottom.push_back("0 with lines lw 1 lc rgb 'black' notitle");
  s += join_plot(bottom);
  s += "unset multiplot\n";
  return s;
}

}  // namespace

Figure thermometer_figure(const ThermometerFigureInput& in, const FigureLayout& layout) {
  require_same(in.plateau_temp_c.size(), in.plateau_freq_hz.size(), "thermometer_figure plateaus");
  require_same(in.log_temp_c.size(), in.log_freq_hz.size(), "thermometer_figure log");
  Figure fig = blank_figure("thermometer", layout);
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
  s += residual_plot(have_log ? log_file : "", have_plateaus ? plateau_file : "");
  fig.body = s;
  return fig;
}

Figure bias_figure(const BiasFigureInput& in, const FigureLayout& layout) {
  require_same(in.plateau_temp_c.size(), in.plateau_bias.size(), "bias_figure plateaus");
  require_same(in.log_temp_c.size(), in.log_bias.size(), "bias_figure log");
  Figure fig = blank_figure("bias", layout);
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
  s += residual_plot(have_log ? log_file : "", have_plateaus ? plateau_file : "");
  fig.body = s;
  return fig;
}

Figure scale_factor_figure(const ScaleFactorFigureInput& in, const FigureLayout& layout) {
  if (in.coefficients_ppm.empty() || !(in.range_max > in.range_min))
    throw DataError("scale_factor_figure: no coefficients or no range");
  Figure fig = blank_figure("scale_factor", layout);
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

}  // namespace resotherm::report
