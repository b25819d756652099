#include "resotherm/workflow/fit_columns.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
#include <span>

#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/topic_option.hpp"
#include "resotherm/workflow/ulog_topic.hpp"
#include "overflow_check.hpp"

namespace resotherm::workflow {

namespace {

// Name of each coefficient: "1", "T", "T^2", ... or the x column names.
std::vector<std::string> term_names(const FitRequest& a, bool polynomial) {
  std::vector<std::string> names;
  if (!a.no_intercept) names.emplace_back("1");
  if (polynomial) {
    for (int k = 1; k <= a.order; ++k) names.push_back(k == 1 ? a.x[0] : a.x[0] + "^" + std::to_string(k));
  } else {
    names.insert(names.end(), a.x.begin(), a.x.end());
  }
  return names;
}

std::string failure_message(const FitRequest& a, const fit::FitResult& r, const std::vector<std::string>& terms) {
  std::string what = r.message;
  if (r.status == fit::FitStatus::rank_deficient && !r.dependent_columns.empty()) {
    std::string cols;
    for (std::size_t c : r.dependent_columns) cols += (cols.empty() ? "'" : ", '") + terms[c] + "'";
    what = fmt::format("rank deficient (rank {} of {} coefficients): {} {} linearly on the other terms", r.rank,
                       r.parameters, cols, r.dependent_columns.size() == 1 ? "depends" : "depend");
  }
  return io::shown_path(a.input) + ": cannot fit '" + a.y + "': " + what;
}

nlohmann::json to_json(const FitRequest& a, bool polynomial, const fit::FitResult& r,
                       const std::vector<std::string>& terms, const std::optional<fit::OrderSelection>& sel) {
  nlohmann::json j;
  j["model"] = polynomial ? "polynomial" : "linear";
  j["input"] = a.input;
  j["x"] = a.x;
  j["y"] = a.y;
  if (polynomial) j["order"] = a.order;
  j["intercept"] = !a.no_intercept;
  j["terms"] = terms;
  j["coefficients"] = r.coefficients;  // NaN never occurs here; std errors may be NaN → null
  j["std_errors"] = nlohmann::json::array();
  for (double se : r.std_errors) j["std_errors"].push_back(std::isfinite(se) ? nlohmann::json(se) : nlohmann::json());
  j["residual_sd"] = std::isfinite(r.residual_sd) ? nlohmann::json(r.residual_sd) : nlohmann::json();
  j["r_squared"] = std::isfinite(r.r_squared) ? nlohmann::json(r.r_squared) : nlohmann::json();
  j["r_squared_definition"] = a.no_intercept ? "1 - RSS/sum(y^2)" : "1 - RSS/sum((y - mean)^2)";
  j["n_points"] = r.points;
  j["n_parameters"] = r.parameters;
  j["rank"] = r.rank;
  j["dof"] = r.dof();
  if (sel) {
    nlohmann::json scores = nlohmann::json::array();
    for (const auto& sc : sel->scores)
      scores.push_back({{"order", sc.order},
                        {"press_per_point", std::isfinite(sc.score) ? nlohmann::json(sc.score) : nlohmann::json()},
                        {"residual_sd", sc.residual_sd},
                        {"p_value", sc.p_value}});
    j["order_selection"] = {{"criterion", sel->criterion}, {"scores", scores}};
  }
  return j;
}

std::string text_or_dash(double v) { return std::isfinite(v) ? io::format_number(v) : std::string("-"); }

std::string table_text(const FitRequest& a, bool polynomial, const fit::FitResult& r, const std::vector<std::string>& terms,
                       const std::optional<fit::OrderSelection>& sel) {
  std::string s;
  auto out = std::back_inserter(s);
  if (sel) {
    fmt::format_to(out, "order chosen by {}\n", sel->criterion);
    fmt::format_to(out, "  {:>5}  {:>24}  {:>24}  {:>10}\n", "order", "PRESS/n", "residual SD", "p-value");
    for (const auto& sc : sel->scores)
      fmt::format_to(out, "  {:>5}  {:>24}  {:>24}  {:>10.3g}{}\n", sc.order, text_or_dash(sc.score),
                 text_or_dash(sc.residual_sd), sc.p_value, sc.order == sel->order ? "  <- chosen" : "");
    fmt::format_to(out, "\n");
  }
  fmt::format_to(out, "fit of '{}' on {}: {}{}\n", a.y,
             polynomial ? "'" + a.x[0] + "'" : std::to_string(a.x.size()) + " columns",
             polynomial ? "polynomial of order " + std::to_string(a.order) : std::string("linear"),
             a.no_intercept ? ", no intercept" : "");
  fmt::format_to(out, "{} points, {} coefficients, {} residual degrees of freedom\n\n", r.points, r.parameters, r.dof());
  std::size_t width = 4;
  for (const auto& t : terms) width = std::max(width, t.size());
  fmt::format_to(out, "  {:<{}}  {:>24}  {:>24}\n", "term", width, "coefficient", "std error");
  for (std::size_t k = 0; k < terms.size(); ++k)
    fmt::format_to(out, "  {:<{}}  {:>24}  {:>24}\n", terms[k], width, io::format_number(r.coefficients[k]),
               text_or_dash(r.std_errors[k]));
  fmt::format_to(out, "\nresidual SD  {}  (units of '{}')\n", text_or_dash(r.residual_sd), a.y);
  fmt::format_to(out, "R²           {}{}\n", text_or_dash(r.r_squared), a.no_intercept ? "  (1 − RSS/Σy², no intercept)" : "");
  return s;
}

}  // namespace

void set_fit_order(FitRequest& a, const std::string& order_text) {
  // Each --x given may list several names (column_names: "a,b", quotes).
  std::vector<std::string> x;
  for (const std::string& text : a.x)
    for (std::string& name : column_names(text, "--x")) x.push_back(std::move(name));
  a.x = std::move(x);
  if (a.x.empty()) throw RequestError("fit: --x needs at least one column");
  refuse_repeated_names(a.x, "--x");
  for (const auto& name : a.x)
    if (name == a.y) throw RequestError(fmt::format("fit: column '{}' is both --y and --x", a.y));
  const bool polynomial = a.x.size() == 1;
  if (order_text == "auto") {
    a.auto_order = true;
    if (!polynomial) throw RequestError("fit: --order auto needs a single --x column");
    if (a.no_intercept) throw RequestError("fit: --order auto fits with an intercept; drop --no-intercept");
    return;
  }
  const char* last = order_text.data() + order_text.size();
  const auto [end, ec] = std::from_chars(order_text.data(), last, a.order);
  if (ec != std::errc() || end != last)
    throw RequestError(fmt::format("fit: --order must be a whole number or 'auto', not '{}'", order_text));
  if (!polynomial && a.order != 1)
    throw RequestError("fit: several --x columns give a linear fit; --order applies to one x");
  if (a.order < (a.no_intercept ? 1 : 0))
    throw RequestError(fmt::format("fit: --order must be at least {}", a.no_intercept ? "1 with --no-intercept" : "0"));
  if (a.order > max_fit_order)
    throw RequestError(fmt::format("fit: --order must be at most {}, not {}", max_fit_order, order_text));
}

namespace {

std::vector<std::string> fit_names(const FitRequest& a) {
  std::vector<std::string> names = a.x;
  names.push_back(a.y);
  return names;
}

// The fit of the columns of `table` (the x, then y), checked.
FitReport fit_table(FitReport rep, const io::ColumnTable& table) {
  FitRequest& a = rep.request;
  rep.polynomial = a.x.size() == 1;
  const std::span<const double> y = table.values.back();
  fit::FitOptions options;
  options.intercept = !a.no_intercept;
  if (a.auto_order) {
    rep.selection = fit::select_polynomial_order(table.values[0], y);
    a.order = rep.selection->order;
    rep.result = rep.selection->fit;
  } else if (rep.polynomial) {
    rep.result = fit::fit_polynomial(table.values[0], y, a.order, options);
  } else {
    std::vector<std::span<const double>> xs(table.values.begin(), table.values.end() - 1);
    rep.result = fit::fit_linear(xs, y, options);
  }
  rep.terms = term_names(a, rep.polynomial);
  if (!rep.result.ok()) throw io::DataError(failure_message(a, rep.result, rep.terms));
  return rep;
}

}  // namespace

FitReport fit_columns(const FitRequest& request) {
  if (ulog_topic_input(request.input, request.topic))
    return fit_columns(request, read_ulog_topic(request.input, request.topic));
  const std::vector<std::string> names = fit_names(request);
  const char delimiter = io::delimiter_option(request.delimiter);
  const io::ColumnTable table = io::read_columns(request.input, names, {.delimiter = delimiter});
  for (std::size_t c = 0; c < names.size(); ++c)  // (else the fit prints NaN)
    detail::refuse_out_of_scale(table.values[c], table.line_numbers, request.input, delimiter, names[c],
                                "a least-squares fit");
  FitReport rep;
  rep.request = request;
  return fit_table(std::move(rep), table);
}

FitReport fit_columns(const FitRequest& request, const LogRecord& log) {
  const std::vector<std::string> names = fit_names(request);
  const io::ColumnTable table = select_columns(log, names);
  for (std::size_t c = 0; c < names.size(); ++c)
    detail::refuse_out_of_scale(table.values[c], table.line_numbers, log, names[c], "a least-squares fit");
  FitReport rep;
  rep.request = request;
  rep.request.input = log.source;  // what the messages and the report name
  return fit_table(std::move(rep), table);
}

std::string fit_json(const FitReport& r) {
  return io::json_text(to_json(r.request, r.polynomial, r.result, r.terms, r.selection)) + "\n";
}

std::string fit_text(const FitReport& r) { return table_text(r.request, r.polynomial, r.result, r.terms, r.selection); }

std::string fit_output(FitRequest request, const std::string& order_text, bool json) {
  set_fit_order(request, order_text);
  const FitReport report = fit_columns(request);
  return json ? fit_json(report) : fit_text(report);
}

}  // namespace resotherm::workflow
