#pragma once
// Compensate a file or stream with a model, sample by sample (seed paper
// eq. (17)), with bounded memory: every input line is passed through byte for
// byte and the compensated rate appended in shortest round-trip form
// (design §5). What `resotherm compensate` runs.
#include <cstdint>
#include <string>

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
  // Model v2 (issue 10).
  std::string sensor_col;             // kind sensor: the temperature column (default: the model's sensor_col)
  std::string out_of_range = "extrapolate";  // extrapolate | clamp | fail
  double time_scale_to_s = 1.0;       // time column unit → s (the rate term's Δt)
  // Several axes in the model: each axis reads the model's rate_col/freq_col
  // and writes <rate_col>_comp; freq_col/rate_col/out_col above serve one axis.
};

struct CompensateSummary {
  std::uint64_t samples = 0;
  std::uint64_t out_of_range = 0;  // outside the calibrated range (compensated anyway; axis 0 for several)
  double freq_min_hz = 0.0, freq_max_hz = 0.0;  // that range, Hz
};

// Throws io::DataError for bad data or a bad model, RequestError for a bad
// --out-col or an output that is one of the inputs.
CompensateSummary compensate_file(const CompensateRequest& request);

// "N samples, M out of the calibrated range f1 .. f2 Hz (p %), compensated anyway".
std::string compensate_summary_text(const CompensateSummary& summary);

}  // namespace resotherm::workflow
