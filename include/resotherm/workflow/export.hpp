#pragma once
// Export a model for firmware: C99 source, PX4 or ArduPilot parameters, or
// the model JSON itself (the firmware module does the work). What
// `resotherm export` runs. Every axis of the model is exported unless one
// is named:
//   c       one NAME.h/NAME.c pair per axis; a model of several axes names
//           them NAME_<axis> (the axis name where it is a C identifier,
//           else axis<i>), each with its own functions and macros;
//   px4 / ardupilot   one file, model axis i in gyro slot i (x, y, z); a
//           one-axis model goes in the slot --axis names (default z).
// Where an axis holds what the autopilots' cubic in the die temperature
// cannot (order > 3, a dT/dt term), the best cubic over its calibrated
// range is exported and what that loses is reported.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/firmware/export_model.hpp"
#include "resotherm/model/gyro_model.hpp"

namespace resotherm::workflow {

struct ExportRequest {
  std::string model_path;           // MODEL.json
  std::string format = "json";      // c | px4-params | ardupilot-params | json
  std::string out_dir;              // created if missing
  std::string prefix = "resotherm_model";  // file names, C functions and macros
  // Empty: every axis. Else the name of one model axis; for a one-axis
  // model x, y, z (or 0, 1, 2) name its PX4/ArduPilot slot instead.
  std::string axis;
  int instance = -1;                // -1: the stack's first (PX4 TC_G0, ArduPilot INS_TCAL1)
  std::optional<std::int64_t> device_id;  // px4: TC_G{n}_ID; default the model's provenance.device_id, else 0
};

struct ExportSummary {
  std::vector<std::string> written;  // paths
  std::vector<std::string> notes;    // one sentence each: float error per C axis, what a cubic loses, slots
};

// One axis of the model as the exporters take it; `path` goes into its provenance.
firmware::ExportModel to_export_model(const model::GyroModel& model, std::size_t axis, const std::string& path);

// What an autopilot's cubic in the die temperature can hold of an axis:
// the axis itself when it fits, else the least-squares cubic over its
// calibrated range (uniform in temperature) without the dT/dt term.
struct AutopilotCubic {
  firmware::ExportModel model;
  double rms_loss = 0.0;  // rms of (model − cubic) over the range, rate unit (the dT/dt term aside)
  double max_loss = 0.0;  // worst |model − cubic| there
  bool refitted = false;  // the order was above 3
  std::optional<firmware::RateTerm> dropped_rate_term;
};
AutopilotCubic autopilot_cubic(const firmware::ExportModel& axis);

// Everything is generated before anything is written: a refusal (io::DataError
// naming the model and the reason) leaves the folder as it was. An instance
// the format does not have, or an axis the model does not have, is a
// RequestError.
ExportSummary export_model_files(const ExportRequest& request);

}  // namespace resotherm::workflow
