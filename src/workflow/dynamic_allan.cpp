#include "resotherm/workflow/dynamic_allan.hpp"

#include <fmt/core.h>

#include <cmath>

#include "record_json.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/report/figures.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/rate_input.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

DynamicAllan analyse_dynamic_allan(const DynamicAllanRequest& request) {
  const AllanRequest& a = request.allan;
  using analysis::Statistic;
  if (!(request.window_s > 0) || !std::isfinite(request.window_s))
    throw RequestError("--window must be a positive number of seconds");
  if (request.step_s && !(*request.step_s > 0 && std::isfinite(*request.step_s)))
    throw RequestError("--step must be a positive number of seconds");
  if (column_names(a.source.column, "--col").size() != 1) throw RequestError("--dynamic takes one column");
  if (a.kind != InputKind::rate) throw RequestError("--dynamic takes a rate column (--kind rate)");
  if (a.source.skip_missing) throw RequestError("--dynamic needs a record without missing samples (--missing error)");
  if (a.stat != Statistic::adev && a.stat != Statistic::oadev && a.stat != Statistic::mdev &&
      a.stat != Statistic::hdev && a.stat != Statistic::ohdev)
    throw RequestError("--dynamic: --stat must be adev, oadev, mdev, hdev or ohdev");
  DynamicAllan d;
  d.request = request;
  d.record = std::move(read_rate_input(a.source, {a.source.column})[0]);  // a CSV file or a ULog topic
  require_varying(d.record);
  const double tau0 = d.record.tau0_s;
  const auto window = static_cast<std::size_t>(std::llround(request.window_s / tau0));
  const double step_s = request.step_s ? *request.step_s : request.window_s / 2;
  const auto step = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(step_s / tau0)));
  if (window < 8 || window > d.record.y.size())
    throw io::DataError(fmt::format("{}: --window {} s is {} samples: a window needs at least 8 and at most the "
                                    "record's {} ({:.6g} s)",
                                    io::shown_path(d.record.path), request.window_s, window, d.record.y.size(),
                                    static_cast<double>(d.record.y.size()) * tau0));
  d.dynamic = analysis::dynamic_deviation(a.stat, d.record.y, tau0, window, step);
  d.record.y = {};
  return d;
}

std::string dynamic_allan_text(const DynamicAllan& d) {
  const auto& dy = d.dynamic;
  const std::string unit = d.record.unit_label();
  std::string out = fmt::format(
      "dynamic {} of rate column '{}' in {}: windows of {} samples ({:.6g} s) every {} samples ({:.6g} s), tau0 = "
      "{:.6g} s (from {}); sigma in {}\n",
      long_name(dy.statistic), d.record.column, io::shown_path(d.record.path), dy.window,
      static_cast<double>(dy.window) * dy.tau0_s, dy.step, static_cast<double>(dy.step) * dy.tau0_s, dy.tau0_s,
      d.record.tau0_source, unit);
  out += fmt::format("{:>12}", "t_centre_s");
  for (double t : dy.tau_s) out += fmt::format("  {:>11}", fmt::format("tau={:.4g}", t));
  out += "\n";
  for (std::size_t w = 0; w < dy.t_centre_s.size(); ++w) {
    out += fmt::format("{:>12.6g}", dy.t_centre_s[w]);
    for (double s : dy.deviation[w]) out += fmt::format("  {:>11.5e}", s);
    out += "\n";
  }
  return out;
}

std::string dynamic_allan_json(const DynamicAllan& d) {
  const auto& dy = d.dynamic;
  nlohmann::json j = provenance_json(d.record, static_cast<std::size_t>(0));
  j.erase("n_samples");
  j["stat"] = std::string(analysis::name(dy.statistic));
  j["statistic"] = std::string("dynamic ") + long_name(dy.statistic);
  j["window_samples"] = dy.window;
  j["step_samples"] = dy.step;
  j["window_s"] = static_cast<double>(dy.window) * dy.tau0_s;
  j["step_s"] = static_cast<double>(dy.step) * dy.tau0_s;
  j["m"] = dy.m;
  j["tau_s"] = dy.tau_s;
  j["t_centre_s"] = dy.t_centre_s;
  j["deviation"] = dy.deviation;  // [window][tau]
  j["units"] = {{"tau_s", "s"}, {"t_centre_s", "s"}, {"deviation", d.record.unit_label()}};
  return io::json_text(j) + "\n";
}

report::Figure dynamic_allan_figure(const DynamicAllan& d) {
  const auto& dy = d.dynamic;
  report::DynamicDeviationFigureInput in;
  in.t_centre_s = dy.t_centre_s;
  in.tau_s = dy.tau_s;
  in.deviation = dy.deviation;
  // gnuplot's enhanced text reads _ as a subscript: rate_dph keeps its underscore as \_.
  std::string column;
  for (char ch : d.record.column) column += ch == '_' ? std::string("\\_") : std::string(1, ch);
  in.statistic = std::string(long_name(dy.statistic)) + " of " + column;
  in.rate_unit = d.record.unit_label();
  report::Figure fig = report::dynamic_deviation_figure(in);
  fig.caption = std::string("Dynamic ") + long_name(dy.statistic) + " of column '" + d.record.column +
                "': σ(τ, t) of windows of " + fmt::format("{:g}", static_cast<double>(dy.window) * dy.tau0_s) +
                " s every " + fmt::format("{:g}", static_cast<double>(dy.step) * dy.tau0_s) +
                " s (Galleani & Tavella 2009); a stationary record keeps one colour along t at every τ.";
  return fig;
}

}  // namespace resotherm::workflow
