// Figures on log τ or log f: the deviation curves with their noise slopes,
// the noise spectrum, and the dynamic deviation's heat map.
#include "resotherm/report/figures.hpp"
#include "resotherm/error.hpp"

#include <algorithm>
#include <cmath>

#include "figure_style.hpp"

namespace resotherm::report {

using namespace figure_style;

Figure deviation_figure(const DeviationFigureInput& in, const FigureLayout& layout) {
  Figure fig = blank_figure("adev", layout);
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
  // The key below the axes (curves run to every corner of a deviation
  // plot), two entries a row (before | after), so that neither covers the other.
  s += "set xlabel 'Averaging time τ (s)'\nset ylabel " + q("σ(τ) (" + in.rate_unit + ")") + "\n";
  std::vector<std::string> all = bands;
  all.insert(all.end(), lines.begin(), lines.end());
  all.insert(all.end(), slopes.begin(), slopes.end());
  std::size_t entries = 0;
  for (const auto& clause : all) entries += clause.find(" notitle") == std::string::npos;
  s += key_below_axes(fig, layout, entries, "horizontal");
  s += join_plot(all);
  fig.body = s;
  return fig;
}

Figure spectrum_figure(const SpectrumFigureInput& in, const FigureLayout& layout) {
  Figure fig = blank_figure("psd", layout);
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
  // The key below the axes, as in deviation_figure: the spectra fill the plot's width.
  s += key_below_axes(fig, layout, all.size(), "vertical");
  s += join_plot(all);
  fig.body = s;
  return fig;
}

Figure dynamic_deviation_figure(const DynamicDeviationFigureInput& in, const FigureLayout& layout) {
  if (in.t_centre_s.empty() || in.tau_s.empty()) throw DataError("dynamic_deviation_figure: no windows");
  require_same(in.deviation.size(), in.t_centre_s.size(), "dynamic_deviation_figure windows");
  Figure fig = blank_figure("dynamic_adev", layout);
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

}  // namespace resotherm::report
