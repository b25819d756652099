#pragma once
// Compensate a log with a model, sample by sample (seed paper eq. (17)): a
// CSV file or stream with bounded memory (every input line passed through
// byte for byte, the compensated rate appended in shortest round-trip form),
// or a record in memory (a ULog topic, Python's arrays). Both run one
// per-sample step. What `resotherm compensate` runs.
#include <cstdint>
#include <string>
#include <vector>

#include "resotherm/core/compensator.hpp"
#include "resotherm/model/gyro_model.hpp"
#include "resotherm/workflow/log_record.hpp"
#include "resotherm/workflow/topic_option.hpp"

namespace resotherm::workflow {

struct CompensateRequest {
  std::string model_path;             // MODEL.json
  std::string input;                  // CSV, "-" = stdin
  std::string out;                    // CSV, "-" = stdout; appears only when complete
  std::string freq_col = "freq_hz";
  std::string rate_col = "rate_dph";
  std::string out_col = "rate_comp";  // the appended column
  std::string time_col = "time_s";    // checked to increase strictly when the input has it ("" = no check)
  std::string delimiter;              // of the input: "" detected (sep= line, header), or , ; tab
  // The model's terms beyond the paper (docs/model-format.md).
  std::string sensor_col;             // kind sensor: the temperature column (default: the model's sensor_col)
  std::string out_of_range = "extrapolate";  // extrapolate | clamp | fail
  double time_scale_to_s = 1.0;       // time column unit → s (the rate term's Δt)
  // Units of the frequency and sensor columns: Hz | kHz, C | K; "" = those
  // of the log the model was calibrated from (its provenance), else Hz, C.
  std::string freq_unit, temp_unit;
  // Several axes in the model: freq_col, rate_col and out_col left at their
  // defaults are the model's own (<rate_col>_comp out); else one name per axis.
};

struct CompensateSummary {
  std::uint64_t samples = 0;
  struct Axis {
    std::string name;                // the rate column
    std::uint64_t out_of_range = 0;  // outside the calibrated range (compensated anyway, or clamped)
    double min = 0.0, max = 0.0;     // that range (±inf: none recorded)
    const char* unit = "Hz";         // of the thermometer: Hz, or °C for a sensor
  };
  std::vector<Axis> axes;
  std::string freq_unit = "Hz", temp_unit = "C";  // as the columns were read
  bool clamped = false;                            // --out-of-range clamp (else extrapolated)
};

// Throws io::DataError for bad data or a bad model, RequestError for a bad
// --out-col or an output that is one of the inputs.
CompensateSummary compensate_file(const CompensateRequest& request);

// The policy `--out-of-range` names (extrapolate, clamp or fail: fail is
// extrapolate here, the caller refuses); RequestError for another word.
core::OutOfRangePolicy range_policy(const std::string& text);

// The run half on a record in memory: the compensated columns (one per
// axis, named as compensate_file appends them) and the summary. The
// request's model_path names the model in messages ("model" when empty);
// input, out and delimiter are not used. Messages name the record's rows.
struct CompensatedColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  CompensateSummary summary;
};
CompensatedColumns compensate_record(const model::GyroModel& model, const CompensateRequest& request,
                                     const LogRecord& log);

// A record compensated into request.out (CSV, "-" = stdout, atomic): its
// columns (each row as the record's row_text spells it) and the compensated
// ones, as compensate_file writes a CSV input's. The model from model_path.
CompensateSummary compensate_record_to_file(const CompensateRequest& request, const LogRecord& log);

// request.input compensated into request.out: with a ULog input
// (ulog_topic_input: a DataError without a topic, RequestError for a topic
// without a ULog) `topic` read into memory, its time column `timestamp` in
// µs unless `given` says the user set --time-col or --time-unit
// (compensate_record_to_file); else compensate_file.
CompensateSummary compensate_input_to_file(CompensateRequest request, const std::string& topic,
                                           const UlogOptionsGiven& given);

// "N samples, M out of the calibrated range f1 .. f2 Hz (p %), compensated
// anyway", an axis at a time for several.
std::string compensate_summary_text(const CompensateSummary& summary);

}  // namespace resotherm::workflow
