// resotherm convert: one topic of a PX4 ULog as CSV.
#include <fmt/core.h>

#include "command.hpp"
#include "resotherm/workflow/convert_topic.hpp"

namespace resotherm::app {

void add_convert_command(CLI::App& app, Runner& run) {
  struct ConvertArgs {
    std::string input, topic, out;
  };
  auto args = std::make_shared<ConvertArgs>();
  auto* sub = app.add_subcommand(
      "convert",
      "Write one topic instance of a PX4 ULog as CSV: a header of its fields as pyulog's ulog2csv names them\n"
      "(timestamp first as in the log, x, gyro_rad[0], a.b; padding left out), one row per data message;\n"
      "integer fields as integers, float fields in shortest round-trip form. Written atomically.");
  sub->add_option("--input", args->input, "PX4 ULog file (.ulg)")->required();
  sub->add_option("--topic", args->topic, "NAME or NAME:INSTANCE (instance 0 by default; see resotherm inspect)")->required();
  sub->add_option("--out", args->out, "CSV to write ('-' = stdout)")->required();
  sub->footer("Example:\n  resotherm convert --input flight.ulg --topic sensor_gyro:1 --out gyro1.csv");
  on_run(sub, run, [args] {
    if (const std::string done = workflow::convert_topic(args->input, args->topic, args->out); !done.empty())
      fmt::print(stderr, "resotherm {}\n", done);
    return exit_ok;
  });
}

}  // namespace resotherm::app
