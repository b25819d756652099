// resotherm inspect: what a log holds, before choosing columns or a topic.
#include <fmt/core.h>

#include "command.hpp"
#include "delimiter_option.hpp"
#include "resotherm/workflow/inspect.hpp"

namespace resotherm::app {

void add_inspect_command(CLI::App& app, Runner& run) {
  struct InspectArgs {
    std::string input, delimiter;
  };
  auto args = std::make_shared<InspectArgs>();
  auto* sub = app.add_subcommand(
      "inspect",
      "What a log holds. A PX4 ULog: each topic instance with data (NAME:INSTANCE, as --topic takes it), its\n"
      "rows, mean rate (Hz) and duration (s) from `timestamp`, and its fields with their types (a constant\n"
      "non-zero integer field, such as device_id, with its value). A CSV: its columns, rows, delimiter and the\n"
      "unit read from each name (rate_dph: °/h, time_s: s, freq_hz: Hz, ...).");
  sub->add_option("FILE", args->input, "ULog (.ulg) or CSV file ('-' = a CSV on stdin)")->required();
  add_delimiter_option(*sub, args->delimiter, "CSV");
  sub->footer(
      "Examples:\n"
      "  resotherm inspect flight.ulg\n"
      "  resotherm inspect chamber.csv");
  on_run(sub, run, [args] {
    fmt::print("{}", workflow::inspect_text(args->input, args->delimiter));
    return exit_ok;
  });
}

}  // namespace resotherm::app
