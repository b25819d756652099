// resotherm compensate: eq. (17) sample by sample, streaming with bounded
// memory (workflow::compensate_file).
#include <fmt/core.h>

#include <memory>

#include "choice_option.hpp"
#include "command.hpp"
#include "delimiter_option.hpp"
#include "ulog_option.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/compensate.hpp"
#include "resotherm/workflow/topic_option.hpp"
#include "resotherm/workflow/ulog_topic.hpp"

namespace resotherm::app {

void add_compensate_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "compensate",
      "Remove the temperature-dependent bias sample by sample, eq. (17): rate − q((f − f0)/k).\n"
      "Streams (bounded memory); the input columns are passed through and the compensated rate\n"
      "appended. Samples outside the calibrated frequency range are compensated, counted and\n"
      "reported on stderr.");
  auto a = std::make_shared<workflow::CompensateRequest>();
  sub->add_option("--model", a->model_path, "Model from `resotherm calibrate` (MODEL.json)")->required();
  auto topic = std::make_shared<std::string>();
  sub->add_option("--input", a->input, "Gyro log CSV ('-' = stdin) or PX4 ULog (with --topic: the output CSV holds its fields)")->required();
  add_topic_option(*sub, *topic);
  sub->add_option("--out", a->out, "Output CSV ('-' = stdout)")->required();
  sub->add_option("--freq-col", a->freq_col,
                  "Resonance frequency column, Hz (a model of several axes: the model's, or one per axis "
                  "a,b,c, or one for all)")
      ->capture_default_str();
  sub->add_option("--rate-col", a->rate_col, "Gyro rate column (several axes: the model's, or one per axis a,b,c)")
      ->capture_default_str();
  sub->add_option("--out-col", a->out_col,
                  "Name of the compensated rate column (several axes: <rate col>_comp, or one per axis a,b,c)")
      ->capture_default_str();
  sub->add_option("--time-col", a->time_col,
                  "Time column, checked to increase strictly if the input has it ('' = no check)")
      ->capture_default_str();
  sub->add_option("--sensor-col", a->sensor_col,
                  "Temperature column for a model whose thermometer is a sensor (default: the model's)");
  sub->add_option("--out-of-range", a->out_of_range,
                  "Outside the calibrated range: extrapolate (counted), clamp (hold the end), fail")
      ->capture_default_str();
  add_choice_option(*sub, "--time-unit", a->time_scale_to_s, Choices<double>{{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}},
                    "Unit of the time column: s, ms, us");
  sub->add_option("--freq-unit", a->freq_unit,
                  "Unit of the frequency column(s): Hz, kHz (default: the calibration log's, as the model records it)");
  sub->add_option("--temp-unit", a->temp_unit,
                  "Unit of a sensor model's temperature column: C, K (default: the calibration log's)");
  add_delimiter_option(*sub, a->delimiter, "Input");
  sub->footer(
      "Example:\n  resotherm compensate --model model.json --input run.csv --out run_comp.csv\n"
      "  resotherm compensate --model model.json --input flight.ulg --topic sensor_gyro --out gyro_comp.csv");
  on_run(sub, run, [sub, a, topic] {
    // A ULog topic: its time column is `timestamp`, in µs, unless told otherwise.
    const workflow::CompensateSummary s = workflow::compensate_input_to_file(
        *a, *topic, {.time_col = sub->count("--time-col") > 0, .time_unit = sub->count("--time-unit") > 0});
    fmt::print(stderr, "resotherm compensate: {}\n", text::terminal(workflow::compensate_summary_text(s)));
    return exit_ok;
  });
}

}  // namespace resotherm::app
