// resotherm fit: least squares on CSV columns (design §5). One x: a
// polynomial of --order; several x: linear in each. Coefficients in plain
// powers / original units, intercept first.
#include <fmt/core.h>

#include <charconv>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "delimiter_option.hpp"
#include "resotherm/workflow/fit_columns.hpp"

namespace resotherm::app {
namespace {

constexpr int max_fit_order = 20;

struct FitArgs {
  workflow::FitRequest request;
  std::string order_text = "1";  // N or "auto"
  bool json = false;
};

int run_fit(FitArgs args) {
  workflow::FitRequest& a = args.request;
  if (a.x.empty()) throw UsageError("fit: --x needs at least one column");
  for (const auto& name : a.x)
    if (name == a.y) throw UsageError("fit: column '" + a.y + "' is both --y and --x");
  const bool polynomial = a.x.size() == 1;
  if (args.order_text == "auto") {
    a.auto_order = true;
    if (!polynomial) throw UsageError("fit: --order auto needs a single --x column");
    if (a.no_intercept) throw UsageError("fit: --order auto fits with an intercept; drop --no-intercept");
  } else {
    const char* first = args.order_text.data();
    const char* last = first + args.order_text.size();
    const auto [end, ec] = std::from_chars(first, last, a.order);
    if (ec != std::errc() || end != last) throw UsageError("fit: --order must be a whole number or 'auto', not '" + args.order_text + "'");
    if (!polynomial && a.order != 1)
      throw UsageError("fit: several --x columns give a linear fit; --order applies to one x");
    if (a.order < (a.no_intercept ? 1 : 0))
      throw UsageError("fit: --order must be at least " + std::string(a.no_intercept ? "1 with --no-intercept" : "0"));
    // Checked before any work: a huge order would size the design matrix
    // first (issue 11). NIST's hardest polynomial (Filip) is order 10.
    if (a.order > max_fit_order)
      throw UsageError("fit: --order must be at most " + std::to_string(max_fit_order) + ", not " + args.order_text);
  }

  const workflow::FitReport report = workflow::fit_columns(a);
  fmt::print("{}", args.json ? workflow::fit_json(report) : workflow::fit_text(report));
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
  sub->add_option("--input", args->request.input, "CSV file ('-' for stdin)")->required();
  sub->add_option("--x", args->request.x, "x column, or several separated by commas (linear in each)")
      ->required()
      ->delimiter(',');
  sub->add_option("--y", args->request.y, "y column")->required();
  sub->add_option("--order", args->order_text,
                  "polynomial order with one x (default 1), or 'auto': the lowest order 1-4 that no\n"
                  "higher order beats in an F-test at 1 % (meant for a few points such as plateau means:\n"
                  "on thousands of raw samples any structure is significant)");
  sub->add_flag("--no-intercept", args->request.no_intercept, "no constant term (R² becomes 1 − RSS/Σy²)");
  add_delimiter_option(*sub, args->request.delimiter);
  sub->add_flag("--json", args->json, "JSON on stdout: coefficients, std_errors, residual_sd, r_squared, ...");
  sub->footer(
      "Example:\n"
      "  resotherm fit --input chamber.csv --x case_temp_c --y rate_dph --order 2 --json\n"
      "  resotherm fit --input longley.csv --x x1,x2,x3,x4,x5,x6 --y y");
  sub->callback([&run, args] { run = [args] { return run_fit(*args); }; });
}

}  // namespace resotherm::app
