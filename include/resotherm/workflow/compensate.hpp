#pragma once
// Compensate a file or stream with a model, sample by sample (seed paper
// eq. (17)), with bounded memory: every input line is passed through byte for
// byte and the compensated rate appended in shortest round-trip form
// (docs/cli-contract.md). What `resotherm compensate` runs.
#include <cstdint>
#include <string>
#include <vector>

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

// "N samples, M out of the calibrated range f1 .. f2 Hz (p %), compensated
// anyway", an axis at a time for several.
std::string compensate_summary_text(const CompensateSummary& summary);

}  // namespace resotherm::workflow
