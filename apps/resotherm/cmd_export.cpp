// resotherm export: the model as firmware (C99 source), PX4 or ArduPilot
// parameters, or the model JSON itself (workflow::export_model_files).
#include <fmt/core.h>

#include <cstdint>
#include <limits>
#include <memory>

#include "command.hpp"
#include "resotherm/firmware/c_export.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/export.hpp"

namespace resotherm::app {

void add_export_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "export",
      "Write the model for firmware: C99 source (float path re-expanded about the centre of the\n"
      "range, double path equal to `compensate`), PX4 or ArduPilot temperature-calibration\n"
      "parameters (temperature-sensor models only), or the model JSON. Every axis of the\n"
      "model is exported: C as one NAME_<axis>.h/.c pair per axis (NAME.h/.c for one axis),\n"
      "PX4/ArduPilot as one file with model axis i in gyro slot x, y, z (or as the axes'\n"
      "names x, y, z say). An axis the autopilots' cubic cannot hold (order > 3, a dT/dt\n"
      "term) is exported as its best cubic over the calibrated range, and what that loses\n"
      "is printed.");
  auto a = std::make_shared<workflow::ExportRequest>();
  sub->add_option("--model", a->model_path, "Model from `resotherm calibrate` (MODEL.json)")->required();
  sub->add_option("--format", a->format, "c | px4-params | ardupilot-params | json")
      ->check(CLI::IsMember({"c", "px4-params", "ardupilot-params", "json"}))
      ->capture_default_str();
  sub->add_option("--out", a->out_dir, "Output folder (created if missing)")->required();
  sub->add_option("--prefix", a->prefix, "Name of the files, and of the C functions and macros")
      ->check([](const std::string& s) { return std::string(firmware::is_c_identifier(s) ? "" : "not a C identifier"); })
      ->capture_default_str();
  sub->add_option("--axis", a->axis,
                  "Export only this model axis (its name, e.g. gx_dps); for a one-axis model, x, y or z\n"
                  "name the PX4/ArduPilot gyro slot instead (default: every axis; one axis goes to z\n"
                  "unless its name is x, y or z)");
  sub->add_option("--instance", a->instance, "px4: n of TC_G{n} (default 0); ardupilot: n of INS_TCAL{n} (default 1)")
      ->check(CLI::NonNegativeNumber);
  // TC_G{n}_ID is an INT32 parameter: a value outside it would be written and never match.
  sub->add_option_function<std::int64_t>("--device-id", [a](std::int64_t id) { a->device_id = id; },
                                         "px4: TC_G{n}_ID, the gyro's device id (a 32-bit integer; default: the\n"
                                         "device_id the calibration log recorded, else 0)")
      ->check(CLI::Range(std::int64_t{std::numeric_limits<std::int32_t>::min()},
                         std::int64_t{std::numeric_limits<std::int32_t>::max()}));
  sub->footer(
      "Examples:\n"
      "  resotherm export --model model.json --format c --out fw --prefix gyro\n"
      "  resotherm export --model model.json --format px4-params --out params\n"
      "  resotherm export --model model.json --format ardupilot-params --out params --axis gz_dps");
  on_run(sub, run, [a] {
    const workflow::ExportSummary s = workflow::export_model_files(*a);
    std::string written;
    for (const auto& w : s.written) written += (written.empty() ? "" : ", ") + w;
    fmt::print(stderr, "resotherm export: wrote {}\n", text::terminal(written));
    for (const auto& note : s.notes) fmt::print(stderr, "resotherm export: {}\n", text::terminal(note));
    return exit_ok;
  });
}

}  // namespace resotherm::app
