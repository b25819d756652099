// resotherm export: the model as firmware (C99 source), PX4 or ArduPilot
// parameters, or the model JSON itself (workflow::export_model_files).
#include <fmt/core.h>

#include <cctype>
#include <cstdint>
#include <limits>
#include <memory>

#include "command.hpp"
#include "resotherm/firmware/autopilot_bias.hpp"
#include "resotherm/workflow/export.hpp"

namespace resotherm::app {

namespace {

struct ExportArgs {
  workflow::ExportRequest request;
  std::string axis = "z";
};

int run_export(ExportArgs a) {
  const auto axis = firmware::parse_axis(a.axis);
  if (!axis) throw UsageError("--axis must be x, y or z, not '" + a.axis + "'");
  a.request.gyro_axis = *axis;
  const auto& r = a.request;
  if (r.format == "px4-params" && r.instance > 3) throw UsageError("--instance: PX4 has TC_G0 .. TC_G3");
  if (r.format == "ardupilot-params" && (r.instance == 0 || r.instance > 3))
    throw UsageError("--instance: ArduPilot has INS_TCAL1 .. INS_TCAL3");
  const workflow::ExportSummary s = workflow::export_model_files(r);
  std::string written;
  for (const auto& w : s.written) written += (written.empty() ? "" : ", ") + w;
  fmt::print(stderr, "resotherm export: wrote {}\n", written);
  if (!s.float_error.empty()) fmt::print(stderr, "resotherm export: {}\n", s.float_error);
  return exit_ok;
}

}  // namespace

void add_export_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "export",
      "Write the model for firmware: C99 source (float path re-expanded about the centre of the\n"
      "range, double path equal to `compensate`), PX4 or ArduPilot temperature-calibration\n"
      "parameters (temperature-sensor models only), or the model JSON.");
  auto a = std::make_shared<ExportArgs>();
  sub->add_option("--model", a->request.model_path, "Model from `resotherm calibrate` (MODEL.json)")->required();
  sub->add_option("--format", a->request.format, "c | px4-params | ardupilot-params | json")
      ->check(CLI::IsMember({"c", "px4-params", "ardupilot-params", "json"}))
      ->capture_default_str();
  sub->add_option("--out", a->request.out_dir, "Output folder (created if missing)")->required();
  sub->add_option("--prefix", a->request.prefix, "Name of the files, and of the C functions and macros")
      ->check([](const std::string& s) {
        if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return std::string("not a C identifier");
        for (char c : s)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return std::string("not a C identifier");
        return std::string();
      })
      ->capture_default_str();
  sub->add_option("--axis", a->axis, "px4/ardupilot: the gyro axis the model is for (x, y, z)")->capture_default_str();
  sub->add_option("--instance", a->request.instance, "px4: n of TC_G{n} (default 0); ardupilot: n of INS_TCAL{n} (default 1)")
      ->check(CLI::NonNegativeNumber);
  // TC_G{n}_ID is an INT32 parameter: a value outside it would be written and never match.
  sub->add_option("--device-id", a->request.device_id, "px4: TC_G{n}_ID, the gyro's device id (a 32-bit integer)")
      ->check(CLI::Range(std::int64_t{std::numeric_limits<std::int32_t>::min()},
                         std::int64_t{std::numeric_limits<std::int32_t>::max()}))
      ->capture_default_str();
  sub->footer(
      "Examples:\n"
      "  resotherm export --model model.json --format c --out fw --prefix gyro_z\n"
      "  resotherm export --model model.json --format px4-params --out params --device-id 2293768");
  sub->callback([&run, a] { run = [a] { return run_export(*a); }; });
}

}  // namespace resotherm::app
