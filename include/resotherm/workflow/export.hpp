#pragma once
// Export a model for firmware: C99 source, PX4 or ArduPilot parameters, or
// the model JSON itself (the firmware module does the work). What
// `resotherm export` runs.
#include <cstdint>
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
  std::size_t model_axis = 0;       // which axis of the model
  int gyro_axis = 2;                // px4/ardupilot: 0 = x, 1 = y, 2 = z
  int instance = -1;                // -1: the stack's first (PX4 TC_G0, ArduPilot INS_TCAL1)
  std::int64_t device_id = 0;       // px4: TC_G{n}_ID
};

struct ExportSummary {
  std::vector<std::string> written;  // paths
  std::string float_error;           // C: the worst float error over the range, as a sentence
};

// One axis of the model as the exporters take it; `path` goes into its provenance.
firmware::ExportModel to_export_model(const model::GyroModel& model, std::size_t axis, const std::string& path);

// Everything is generated before anything is written: a refusal (io::DataError
// naming the model and the reason) leaves the folder as it was. An instance
// the format does not have is a RequestError.
ExportSummary export_model_files(const ExportRequest& request);

}  // namespace resotherm::workflow
