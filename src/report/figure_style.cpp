#include "figure_style.hpp"

#include <algorithm>
#include <cstdio>
#include <fmt/core.h>
#include <utility>

#include "resotherm/error.hpp"
#include "resotherm/core/polynomial.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::report {

FigureLayout narrow_layout() { return FigureLayout{420, "sans,13", 12}; }

TimeAxis choose_time_axis(double span_s) {
  if (span_s > 3.0 * 3600.0) return {3600.0, "h"};
  if (span_s > 3.0 * 60.0) return {60.0, "min"};
  return {1.0, "s"};
}

}  // namespace resotherm::report

namespace resotherm::report::figure_style {

std::string num(double v) { return io::format_number(v); }
std::string short_num(double v, int digits) {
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

Figure blank_figure(std::string name, const FigureLayout& layout) {
  Figure fig;
  fig.name = std::move(name);
  fig.width_px = layout.width_px;
  fig.font = layout.font;
  return fig;
}

std::string side_margins(const FigureLayout& layout) {
  const double left_px = layout.narrow() ? 84.0 : 104.0, right_px = 24.0;
  const double w = layout.width_px;
  // Narrow: the y label nearer the tic labels, or it starts left of the canvas.
  return "set lmargin at screen " + io::format_number(std::round(left_px / w * 1000) / 1000) +
         "\nset rmargin at screen " + io::format_number(std::round((1.0 - right_px / w) * 1000) / 1000) + "\n" +
         (layout.narrow() ? "set ylabel offset 1.5,0\n" : "");
}

double key_row_px(const FigureLayout& layout) { return 2.0 * layout.key_font_pt; }

std::string key_headroom(std::size_t entries, double panel_px, double row_px) {
  const double key_px = row_px * static_cast<double>(entries) + 12.0;
  const double fraction = std::min(1.5, key_px / std::max(panel_px - key_px, 60.0));
  return "set offsets graph 0, graph 0, graph " + io::format_number(std::round(fraction * 100.0) / 100.0) +
         ", graph 0\n";
}

std::string key_below_axes(Figure& fig, const FigureLayout& layout, std::size_t entries, const char* order) {
  // Narrow: one entry a row (two would not fit side by side). Key rows of
  // ~18 px; the tic labels and the x label ~62 px above the key.
  const std::size_t cols = layout.narrow() ? 1 : 2;
  const std::size_t rows = std::max<std::size_t>(1, (entries + cols - 1) / cols);
  const double key_px = (layout.narrow() ? 20.0 : 18.5) * static_cast<double>(rows) + 10.0;
  const double key_bottom_px = 12.0, plot_bottom_px = key_bottom_px + key_px + 62.0;
  fig.height_px = static_cast<int>(std::lround(450.0 + plot_bottom_px));
  const double h = fig.height_px;
  return "set bmargin at screen " + num(std::round(plot_bottom_px / h * 1000) / 1000) + "\n" +
         "set key at screen 0.5, screen " + num(std::round((key_bottom_px + key_px / 2) / h * 1000) / 1000) +
         " center center " + order + " maxcols " + std::to_string(cols) + " maxrows " + std::to_string(rows) +
         (layout.narrow() ? " Left reverse width 3\n" : " width -4\n");
}

std::string join_plot(const std::vector<std::string>& clauses) {
  std::string s = "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) s += (i ? ", \\\n     " : "") + clauses[i];
  return s + "\n";
}

std::string Range::gnuplot(double pad) const {
  if (empty()) return "[*:*]";
  const double span = hi > lo ? hi - lo : std::max(1.0, std::abs(lo) * 0.01);
  return "[" + num(lo - pad * span) + ":" + num(hi + pad * span) + "]";
}

std::string decade_range(const Range& r) {
  if (r.empty() || r.lo <= 0.0) return "[*:*]";
  const double lo = std::pow(10.0, std::floor(std::log10(r.lo)));
  double hi = std::pow(10.0, std::ceil(std::log10(r.hi)));
  if (hi <= lo) hi = lo * 10.0;
  return "[" + num(lo) + ":" + num(hi) + "]";
}

std::string polynomial_function(const std::vector<double>& c) {
  if (c.empty()) return "q(x) = 0\n";
  std::string expr = num(c.back());
  for (std::size_t i = c.size() - 1; i-- > 0;) expr = num(c[i]) + " + x*(" + expr + ")";
  return "q(x) = " + expr + "\n";
}

double polynomial(const std::vector<double>& c, double x) { return core::evaluate_polynomial(c.data(), c.size(), x); }

void require_same(std::size_t a, std::size_t b, const char* what) {
  if (a != b) throw DataError(fmt::format("{}: vectors differ in length", what));
}

std::vector<double> scaled(const std::vector<double>& v, double divisor) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] / divisor;
  return out;
}

std::string tau_text(double tau_s) { return num(tau_s) + " s"; }

}  // namespace resotherm::report::figure_style
