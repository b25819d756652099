#include "cli.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <exception>
#include <iterator>
#include <string_view>

#include "finite_option.hpp"
#include "resotherm/error.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/version.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::app {
namespace {

// Decimal numbers only, on every numeric option, subcommands' included
// (the type name is "FLOAT:POSITIVE" and so on with a check).
void check_decimal_numbers(CLI::App& app) {
  static const CLI::Validator signed_integer = integer_number(true), unsigned_integer = integer_number(false);
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name();
    if (type.starts_with("FLOAT")) o->transform(decimal_number);
    else if (type.starts_with("UINT")) o->transform(unsigned_integer);
    else if (type.starts_with("INT")) o->transform(signed_integer);
  }
  for (CLI::App* sub : app.get_subcommands({})) check_decimal_numbers(*sub);
}

// A value that is one of the command's own options ("--out --help"): the
// value was left out and CLI11 took the next option for it (a file named
// "--help" was written).
void refuse_options_as_values(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_size() == 0) continue;  // a flag takes no value
    const CLI::App* owner = &app;
    o->check(CLI::Validator(
        [owner](std::string& text) -> std::string {
          if (text.size() < 2 || text[0] != '-') return "";
          const std::string name = text.substr(0, text.find('='));
          for (const CLI::Option* other : owner->get_options())
            if (other->check_name(name)) return fmt::format("expected a value, not the option {}", name);
          return "";
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands({})) refuse_options_as_values(*sub);
}

// The one place where what escapes a command meets the command-line
// contract: its exit status and one line on stderr, through text::terminal
// (messages quote file names and cells).
//   RequestError (UsageError too)  2  "resotherm: <message>"
//   DataError                      1  "resotherm: error: <message>"
//   anything else                  1  "resotherm: error: <message>" (a failed run)
int exit_status_of(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const workflow::UnknownSampleInterval& e) {
    fmt::print(stderr, "resotherm: {}: give --time-col C (a time column in s) or --rate-hz R\n",
               text::terminal(e.what()));
    return exit_usage;
  } catch (const RequestError& e) {
    fmt::print(stderr, "resotherm: {}\n", text::terminal(e.what()));
    return exit_usage;
  } catch (const DataError& e) {
    fmt::print(stderr, "resotherm: error: {}\n", text::terminal(e.what()));
    return exit_data;
  } catch (const std::exception& e) {
    fmt::print(stderr, "resotherm: error: {}\n", text::terminal(e.what()));
    return exit_data;
  } catch (...) {
    fmt::print(stderr, "resotherm: error: an exception that is not a std::exception\n");
    return exit_data;
  }
}

}  // namespace

void add_all_commands(CLI::App& app, Runner& run, std::string_view only) {
  app.description(
      "resotherm: temperature compensation of vibratory gyroscopes without a temperature\n"
      "sensor; the resonance frequency is the thermometer (Zheng et al. 2017).\n\n"
      "Typical session:\n"
      "  resotherm simulate --scenario paper-chamber --out chamber.csv\n"
      "  resotherm calibrate --input chamber.csv --out model.json\n"
      "  resotherm simulate --scenario paper-static --out run.csv\n"
      "  resotherm compensate --model model.json --input run.csv --out run_comp.csv\n"
      "  resotherm stability --input run_comp.csv --col rate_comp\n");
  app.set_version_flag("--version", resotherm::version);
  // Bad usage is one line, like every other error (CLI11's default adds a
  // second, "Run with --help for more information.").
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return fmt::format("resotherm: {} (see --help)\n", text::terminal(e.what()));
  });
  app.require_subcommand(1);
  struct Command {
    std::string_view name;
    void (*add)(CLI::App&, Runner&);
  };
  static constexpr Command commands[] = {
      {"simulate", add_simulate_command}, {"calibrate", add_calibrate_command}, {"compensate", add_compensate_command},
      {"stability", add_stability_command}, {"adev", add_adev_command}, {"fit", add_fit_command},
      {"demo", add_demo_command}, {"report", add_report_command}, {"export", add_export_command},
      {"batch", add_batch_command}, {"db", add_db_command}, {"hat", add_hat_command}, {"noise", add_noise_command},
      {"inspect", add_inspect_command}, {"convert", add_convert_command}};
  const bool known =
      std::any_of(std::begin(commands), std::end(commands), [&](const Command& c) { return c.name == only; });
  for (const Command& c : commands)
    if (!known || c.name == only) c.add(app, run);
  check_decimal_numbers(app);
  refuse_options_as_values(app);
}

int run_cli(int argc, const char* const* argv) {
  CLI::App app{"", "resotherm"};
  Runner run;
  add_all_commands(app, run, argc > 1 ? argv[1] : "");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_usage;
  } catch (...) {
    // An option parsed by the workflow's own parser refuses bad text with its
    // RequestError (--rate-unit: workflow::rate_unit_option).
    return exit_status_of(std::current_exception());
  }
  try {
    const int status = run ? run() : exit_usage;
    io::finish_stdout();  // a full disk loses printed results: an error, not exit 0
    return status;
  } catch (...) {
    return exit_status_of(std::current_exception());
  }
}

}  // namespace resotherm::app
