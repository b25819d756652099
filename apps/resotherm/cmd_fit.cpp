// resotherm fit: least squares on CSV columns (design §5). One x: a
// polynomial of --order; several x: linear in each. Coefficients in plain
// powers / original units, intercept first.
#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <optional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "command.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/fit/least_squares.hpp"
#include "resotherm/fit/order_selection.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::app {
namespace {

struct FitArgs {
  std::string input;
  std::vector<std::string> x;
  std::string y;
  std::string order_text = "1";  // N or "auto"
  int order = 1;                 // resolved
  bool auto_order = false;
  bool no_intercept = false;
  bool json = false;
};

// Name of each coefficient: "1", "T", "T^2", ... or the x column names.
std::vector<std::string> term_names(const FitArgs& a, bool polynomial) {
  std::vector<std::string> names;
  if (!a.no_intercept) names.emplace_back("1");
  if (polynomial) {
    for (int k = 1; k <= a.order; ++k) names.push_back(k == 1 ? a.x[0] : a.x[0] + "^" + std::to_string(k));
  } else {
    names.insert(names.end(), a.x.begin(), a.x.end());
  }
  return names;
}

std::string failure_message(const FitArgs& a, const fit::FitResult& r, const std::vector<std::string>& terms) {
  std::string what = r.message;
  if (r.status == fit::FitStatus::rank_deficient && !r.dependent_columns.empty()) {
    std::string cols;
    for (std::size_t c : r.dependent_columns) cols += (cols.empty() ? "'" : ", '") + terms[c] + "'";
    what = "rank deficient (rank " + std::to_string(r.rank) + " of " + std::to_string(r.parameters) +
           " coefficients): " + cols + (r.dependent_columns.size() == 1 ? " depends" : " depend") +
           " linearly on the other terms";
  }
  return (a.input == "-" ? std::string("<stdin>") : a.input) + ": cannot fit '" + a.y + "': " + what;
}

nlohmann::json to_json(const FitArgs& a, bool polynomial, const fit::FitResult& r,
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

void print_table(const FitArgs& a, bool polynomial, const fit::FitResult& r, const std::vector<std::string>& terms,
                 const std::optional<fit::OrderSelection>& sel) {
  if (sel) {
    fmt::print("order chosen by {}\n", sel->criterion);
    fmt::print("  {:>5}  {:>24}  {:>24}  {:>10}\n", "order", "PRESS/n", "residual SD", "p-value");
    for (const auto& sc : sel->scores)
      fmt::print("  {:>5}  {:>24}  {:>24}  {:>10.3g}{}\n", sc.order, text_or_dash(sc.score),
                 text_or_dash(sc.residual_sd), sc.p_value, sc.order == sel->order ? "  <- chosen" : "");
    fmt::print("\n");
  }
  fmt::print("fit of '{}' on {}: {}{}\n", a.y,
             polynomial ? "'" + a.x[0] + "'" : std::to_string(a.x.size()) + " columns",
             polynomial ? "polynomial of order " + std::to_string(a.order) : std::string("linear"),
             a.no_intercept ? ", no intercept" : "");
  fmt::print("{} points, {} coefficients, {} residual degrees of freedom\n\n", r.points, r.parameters, r.dof());
  std::size_t width = 4;
  for (const auto& t : terms) width = std::max(width, t.size());
  fmt::print("  {:<{}}  {:>24}  {:>24}\n", "term", width, "coefficient", "std error");
  for (std::size_t k = 0; k < terms.size(); ++k)
    fmt::print("  {:<{}}  {:>24}  {:>24}\n", terms[k], width, io::format_number(r.coefficients[k]),
               text_or_dash(r.std_errors[k]));
  fmt::print("\nresidual SD  {}  (units of '{}')\n", text_or_dash(r.residual_sd), a.y);
  fmt::print("R²           {}{}\n", text_or_dash(r.r_squared), a.no_intercept ? "  (1 − RSS/Σy², no intercept)" : "");
}

int run_fit(FitArgs a) {
  if (a.x.empty()) throw UsageError("fit: --x needs at least one column");
  for (const auto& name : a.x)
    if (name == a.y) throw UsageError("fit: column '" + a.y + "' is both --y and --x");
  const bool polynomial = a.x.size() == 1;
  if (a.order_text == "auto") {
    a.auto_order = true;
    if (!polynomial) throw UsageError("fit: --order auto needs a single --x column");
    if (a.no_intercept) throw UsageError("fit: --order auto fits with an intercept; drop --no-intercept");
  } else {
    const char* first = a.order_text.data();
    const char* last = first + a.order_text.size();
    const auto [end, ec] = std::from_chars(first, last, a.order);
    if (ec != std::errc() || end != last) throw UsageError("fit: --order must be a whole number or 'auto', not '" + a.order_text + "'");
    if (!polynomial && a.order != 1)
      throw UsageError("fit: several --x columns give a linear fit; --order applies to one x");
    if (a.order < (a.no_intercept ? 1 : 0))
      throw UsageError("fit: --order must be at least " + std::string(a.no_intercept ? "1 with --no-intercept" : "0"));
  }

  std::vector<std::string> names = a.x;
  names.push_back(a.y);
  const io::ColumnTable table = io::read_columns(a.input, names);
  const std::span<const double> y = table.values.back();
  fit::FitOptions options;
  options.intercept = !a.no_intercept;
  fit::FitResult r;
  std::optional<fit::OrderSelection> sel;
  if (a.auto_order) {
    sel = fit::select_polynomial_order(table.values[0], y);
    a.order = sel->order;
    r = sel->fit;
  } else if (polynomial) {
    r = fit::fit_polynomial(table.values[0], y, a.order, options);
  } else {
    std::vector<std::span<const double>> xs(table.values.begin(), table.values.end() - 1);
    r = fit::fit_linear(xs, y, options);
  }
  if (!r.ok()) throw io::DataError(failure_message(a, r, term_names(a, polynomial)));
  const auto terms = term_names(a, polynomial);
  if (a.json) {
    fmt::print("{}\n", io::json_text(to_json(a, polynomial, r, terms, sel)));
  } else {
    print_table(a, polynomial, r, terms, sel);
  }
  return exit_ok;
}

}  // namespace

void add_fit_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "fit",
      "Least-squares fit of CSV columns: a polynomial in one x (--order), or linear in several x.\n"
      "Centred, scaled Householder QR; coefficients in plain powers (intercept first) with\n"
      "standard errors, residual SD and R². A rank-deficient design is an error (exit 1).");
  auto args = std::make_shared<FitArgs>();
  sub->add_option("--input", args->input, "CSV file ('-' for stdin)")->required();
  sub->add_option("--x", args->x, "x column, or several separated by commas (linear in each)")
      ->required()
      ->delimiter(',');
  sub->add_option("--y", args->y, "y column")->required();
  sub->add_option("--order", args->order_text,
                  "polynomial order with one x (default 1), or 'auto': the lowest order 1-4 that no\n"
                  "higher order beats in an F-test at 1 % (meant for a few points such as plateau means:\n"
                  "on thousands of raw samples any structure is significant)");
  sub->add_flag("--no-intercept", args->no_intercept, "no constant term (R² becomes 1 − RSS/Σy²)");
  sub->add_flag("--json", args->json, "JSON on stdout: coefficients, std_errors, residual_sd, r_squared, ...");
  sub->footer(
      "Example:\n"
      "  resotherm fit --input chamber.csv --x case_temp_c --y rate_dph --order 2 --json\n"
      "  resotherm fit --input longley.csv --x x1,x2,x3,x4,x5,x6 --y y");
  sub->callback([&run, args] { run = [args] { return run_fit(*args); }; });
}

}  // namespace resotherm::app
