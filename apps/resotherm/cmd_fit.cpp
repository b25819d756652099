// resotherm fit: least squares on CSV columns (docs/cli-contract.md). One x: a
// polynomial of --order; several x: linear in each. Coefficients in plain
// powers / original units, intercept first.
#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "delimiter_option.hpp"
#include "ulog_option.hpp"
#include "resotherm/workflow/fit_columns.hpp"

namespace resotherm::app {

void add_fit_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "fit",
      "Least-squares fit of CSV columns: a polynomial in one x (--order), or linear in several x.\n"
      "Centred, scaled Householder QR; coefficients in plain powers (intercept first) with\n"
      "standard errors, residual SD and R². A rank-deficient design is an error (exit 1).");
  struct FitArgs {
    workflow::FitRequest request;
    std::string order_text = "1";  // N or "auto"
    bool json = false;
  };
  auto args = std::make_shared<FitArgs>();
  sub->add_option("--input", args->request.input, "CSV file ('-' for stdin) or PX4 ULog (with --topic)")->required();
  add_topic_option(*sub, args->request.topic);
  sub->add_option("--x", args->request.x,
                  "x column, or several separated by commas or given again (linear in each; a name with a comma in "
                  "double quotes, as in a CSV header)")
      ->required();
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
      "  resotherm fit --input longley.csv --x x1,x2,x3,x4,x5,x6 --y y\n"
      "  resotherm fit --input warmup.ulg --topic sensor_gyro --x temperature --y x --order 3");
  on_run(sub, run, [args] {
    fmt::print("{}", workflow::fit_output(args->request, args->order_text, args->json));
    return exit_ok;
  });
}

}  // namespace resotherm::app
