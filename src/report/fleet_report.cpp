#include "resotherm/report/fleet_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "resotherm/io/number_text.hpp"
#include "resotherm/model/rate_unit_label.hpp"

namespace resotherm::report {

namespace {

std::string num(double v) { return io::format_number(v); }

// The lot's rate unit as the figures label it: the last unit's that states one.
std::string rate_label(const FleetReportRequest& r) {
  std::string rate = "rate unit";
  for (const auto& u : r.units)
    if (u.model && u.model->units.rate != model::RateUnitLabel{}) rate = model::symbol(u.model->units.rate);
  return rate;
}

std::string sig(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

struct Quantity {
  std::string key, label;  // file-name word, axis label with unit
  std::vector<double> values, outlier_values;
};

std::vector<Quantity> quantities(const FleetReportRequest& r) {
  const std::string rate = rate_label(r);
  std::vector<Quantity> q{{"k", "k (Hz/°C)", {}, {}}, {"f0", "f0 (Hz)", {}, {}}};
  std::size_t n_coef = 0;
  for (const auto& u : r.units)
    if (u.ok && u.model) n_coef = std::max(n_coef, u.model->axis().bias.coefficients.size());
  for (std::size_t i = 0; i < n_coef; ++i)
    q.push_back({"c" + std::to_string(i),
                 "bias c" + std::to_string(i) + " (" + rate + (i == 0 ? "" : i == 1 ? "/°C" : "/°C^" + std::to_string(i)) + ")",
                 {}, {}});
  for (const auto& u : r.units) {
    if (!u.ok || !u.model) continue;
    const auto& a = u.model->axis();
    std::vector<double> v{a.thermometer.k_hz_per_c, a.thermometer.f0_hz};
    for (std::size_t i = 0; i < n_coef; ++i) v.push_back(i < a.bias.coefficients.size() ? a.bias.coefficients[i] : NAN);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) continue;
      q[i].values.push_back(v[i]);
      if (!u.outlier_reasons.empty()) q[i].outlier_values.push_back(v[i]);
    }
  }
  return q;
}

Figure histogram(const Quantity& q) {
  Figure fig;
  fig.name = "fleet_hist_" + q.key;
  fig.caption = "Histogram of " + q.label + " over the lot's calibrated units; out-of-family units marked in red.";
  fig.width_px = 640;
  fig.height_px = 360;
  const auto [lo_it, hi_it] = std::minmax_element(q.values.begin(), q.values.end());
  double lo = *lo_it, hi = *hi_it;
  // Sturges' rule for the bin count, at least 5.
  const std::size_t bins = std::max<std::size_t>(5, static_cast<std::size_t>(std::ceil(std::log2(q.values.size()) + 1)));
  if (hi == lo) {
    const double pad = lo != 0.0 ? std::abs(lo) * 1e-6 : 1e-9;
    lo -= pad;
    hi += pad;
  }
  const double width = (hi - lo) / static_cast<double>(bins);
  DataSet counts{"counts", {"centre", "count"}, {{}, {}}};
  std::vector<double> n(bins, 0.0);
  for (double v : q.values)
    n[std::min(bins - 1, static_cast<std::size_t>((v - lo) / width))] += 1.0;
  for (std::size_t b = 0; b < bins; ++b) {
    counts.values[0].push_back(lo + (static_cast<double>(b) + 0.5) * width);
    counts.values[1].push_back(n[b]);
  }
  fig.data.push_back(counts);
  std::string s = "set style fill solid 0.6 border lc rgb '#1f4e79'\nset boxwidth " + num(0.9 * width) + "\n";
  s += "set xlabel " + gnuplot_quote(q.label) + "\nset ylabel 'units'\nset yrange [0:*]\nset grid ytics\n";
  s += "set xrange [" + num(lo - width) + ":" + num(hi + width) + "]\nset key top right\n";
  s += "plot '" + data_file_name(fig.name, "counts") + "' using 1:2 with boxes lc rgb '#5b9bd5' title 'units'";
  if (!q.outlier_values.empty()) {
    DataSet out{"outliers", {"value", "y"}, {q.outlier_values, std::vector<double>(q.outlier_values.size(), 0.25)}};
    fig.data.push_back(out);
    s += ", '" + data_file_name(fig.name, "outliers") + "' using 1:2 with points pt 7 ps 1.5 lc rgb '#c00000' title 'out of family'";
  }
  fig.body = s + "\n";
  return fig;
}

Figure bias_curves(const FleetReportRequest& r) {
  Figure fig;
  fig.name = "fleet_bias";
  fig.caption = "Every calibrated unit's bias curve q(T̂) over its calibrated range; out-of-family units in red.";
  double tmin = INFINITY, tmax = -INFINITY;
  for (const auto& u : r.units)
    if (u.ok && u.model) {
      const auto& range = u.model->axis().range;
      if (std::isfinite(range.temp_hat_min_c)) tmin = std::min(tmin, range.temp_hat_min_c);
      if (std::isfinite(range.temp_hat_max_c)) tmax = std::max(tmax, range.temp_hat_max_c);
    }
  if (!(tmin < tmax)) tmin = -10.0, tmax = 50.0;
  constexpr int steps = 60;
  DataSet family{"family", {"temp_c"}, {{}}}, outliers{"outliers", {"temp_c"}, {{}}};
  for (int i = 0; i <= steps; ++i) {
    const double t = tmin + (tmax - tmin) * i / steps;
    family.values[0].push_back(t);
    outliers.values[0].push_back(t);
  }
  std::string outlier_names;
  for (const auto& u : r.units) {
    if (!u.ok || !u.model) continue;
    const auto& c = u.model->axis().bias.coefficients;
    std::vector<double> q;
    for (double t : family.values[0]) {
      double y = 0.0;
      for (std::size_t i = c.size(); i-- > 0;) y = y * t + c[i];
      q.push_back(y);
    }
    DataSet& d = u.outlier_reasons.empty() ? family : outliers;
    d.columns.push_back(u.unit_id);
    d.values.push_back(std::move(q));
    if (!u.outlier_reasons.empty()) outlier_names += (outlier_names.empty() ? "" : " ") + u.unit_id;
  }
  const std::string rate = rate_label(r);
  std::string s = "set xlabel 'T̂ (°C)'\nset ylabel " + gnuplot_quote("bias q(T̂) (" + rate + ")") +
                  "\nset grid\nset key top right\nset xrange [" + num(tmin) + ":" + num(tmax) + "]\n";
  std::vector<std::string> plots;
  const std::size_t nf = family.values.size() - 1, no = outliers.values.size() - 1;
  if (nf) {
    fig.data.push_back(family);
    plots.push_back("for [i=2:" + std::to_string(nf + 1) + "] '" + data_file_name(fig.name, "family") +
                    "' using 1:i with lines lw 1 lc rgb '#9db7d5' title (i == 2 ? 'in family (" +
                    std::to_string(nf) + ")' : '')");
  }
  if (no) {
    fig.data.push_back(outliers);
    s += "outliers = " + gnuplot_quote(outlier_names) + "\n";
    plots.push_back("for [i=2:" + std::to_string(no + 1) + "] '" + data_file_name(fig.name, "outliers") +
                    "' using 1:i with lines lw 2.5 lc rgb '#c00000' title word(outliers, i - 1)");
  }
  if (plots.empty()) plots.push_back("0 with lines lc rgb 'black' title 'no calibrated unit'");
  s += "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n     " : "") + plots[i];
  fig.body = s + "\n";
  return fig;
}

}  // namespace

std::vector<Figure> fleet_figures(const FleetReportRequest& request) {
  std::vector<Figure> figs;
  for (const Quantity& q : quantities(request))
    if (q.values.size() >= 2) figs.push_back(histogram(q));
  figs.push_back(bias_curves(request));
  return figs;
}

FleetReportSummary write_fleet_report(const FleetReportRequest& request, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::vector<Figure> figs = fleet_figures(request);
  const auto rendered = render_figures(figs, dir, request.render);
  HtmlReport page;
  page.title = request.title;
  page.subtitle = request.subtitle;
  page.facts = request.facts;
  page.commands = request.commands;
  page.generator = request.generator;

  Section units;
  units.heading = "Units";
  Table t;
  t.caption = "Each unit's latest calibration";
  t.header = {"unit", "version", "status", "k (Hz/°C)", "f0 (Hz)", "bias coefficients c0, c1, … (ascending powers of T̂)",
              "out of family", "report"};
  for (const auto& u : request.units) {
    std::string k = "-", f0 = "-", coef = "-";
    if (u.ok && u.model) {
      const auto& a = u.model->axis();
      k = sig(a.thermometer.k_hz_per_c, 6);
      f0 = sig(a.thermometer.f0_hz, 10);
      coef.clear();
      for (double c : a.bias.coefficients) coef += (coef.empty() ? "" : ", ") + sig(c, 5);
    }
    std::string flags;
    for (const auto& why : u.outlier_reasons) flags += (flags.empty() ? "" : "; ") + why;
    t.rows.push_back({u.unit_id, std::to_string(u.version), u.ok ? "ok" : "failed: " + u.error, k, f0, coef,
                      flags.empty() ? "" : flags, u.report_href.empty() ? "-" : u.unit_id + " report"});
    t.hrefs.push_back(std::vector<std::string>(t.header.size()));
    t.hrefs.back().back() = u.report_href;  // the report column links the unit's own report
  }
  t.note = "The report column links the unit's own report (DIR/<unit>/index.html) where one exists.";
  units.tables.push_back(t);
  for (const auto& extra : request.tables) units.tables.push_back(extra);
  Section figures;
  figures.heading = "Distributions and bias curves";
  for (std::size_t i = 0; i < figs.size(); ++i) {
    FigureEntry e;
    e.svg_file = rendered[i].svg.filename().string();
    e.caption = figs[i].caption;
    e.script_file = rendered[i].script.filename().string();
    for (const auto& d : rendered[i].data) e.data_files.push_back(d.filename().string());
    figures.figures.push_back(e);
  }
  for (const auto& u : request.units)
    if (!u.report_href.empty()) page.files.push_back({u.unit_id, u.report_href, u.report_href});
  page.sections = {units, figures};
  FleetReportSummary summary;
  summary.index = write_html_report(page, dir);
  summary.figures = figs.size();
  return summary;
}

}  // namespace resotherm::report
