#pragma once
// What every figure of report/figures.hpp shares: colours, number text for
// gnuplot, the common settings, margins and key placement in pixels, axis
// ranges, and the two-panel layout (a plot above, its residuals below).
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "resotherm/report/figures.hpp"

namespace resotherm::report::figure_style {

// Colours that stay distinct in print and for most colour-blind readers.
inline constexpr const char* colour_raw = "#d62728";        // before compensation
inline constexpr const char* colour_raw_band = "#f4a6a6";
inline constexpr const char* colour_comp = "#1f5fa8";       // after
inline constexpr const char* colour_comp_band = "#9ec3e6";
inline constexpr const char* colour_points = "#d62728";
inline constexpr const char* colour_log = "#8fb8de";
inline const std::vector<std::string> palette = {"#1f5fa8", "#e07b00", "#2ca02c", "#9467bd", "#8c564b", "#d62728"};

std::string num(double v);                       // shortest round-trip form
std::string short_num(double v, int digits = 6);  // %.*g, for titles
std::string q(const std::string& s);              // gnuplot_quote

// grid, key box, border and tics of every figure.
std::string preamble(const FigureLayout& layout);
// A figure named `name` on its layout's canvas and font.
Figure blank_figure(std::string name, const FigureLayout& layout);
// Left and right margins in pixels (tic labels and the y label need the same
// pixels at any width), as screen fractions.
std::string side_margins(const FigureLayout& layout);
// Key rows' height in pixels at the layout's key font.
double key_row_px(const FigureLayout& layout);
// Room above the curves for a key of `entries` rows inside the top of a
// panel of `panel_px` pixels, so the key never hides data.
std::string key_headroom(std::size_t entries, double panel_px, double row_px = 22.0);
// The key below the axes of a log-log figure at fixed pixels, `entries`
// titled entries two a row (one when narrow) under the x label, which keeps
// ~62 px of its own; sets the figure's height to fit. `order` is gnuplot's
// "horizontal" or "vertical".
std::string key_below_axes(Figure& fig, const FigureLayout& layout, std::size_t entries, const char* order);
std::string join_plot(const std::vector<std::string>& clauses);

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
  std::string gnuplot(double pad = 0.04) const;
};
// Whole decades around the data, so log axes always carry labelled tics.
std::string decade_range(const Range& r);

// Two panels sharing x: a main plot above, its residuals below.
inline constexpr const char* upper_panel = "set tmargin at screen 0.93\nset bmargin at screen 0.45\n";
inline constexpr const char* lower_panel = "set tmargin at screen 0.38\nset bmargin at screen 0.13\n";

// q(x) = c0 + x*(c1 + x*(c2 + ...)) for gnuplot, full precision.
std::string polynomial_function(const std::vector<double>& c);
double polynomial(const std::vector<double>& c, double x);  // core::evaluate_polynomial

// A DataError naming `what` when a != b.
void require_same(std::size_t a, std::size_t b, const char* what);

std::vector<double> scaled(const std::vector<double>& v, double divisor);
std::string tau_text(double tau_s);  // "10 s"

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

}  // namespace resotherm::report::figure_style
