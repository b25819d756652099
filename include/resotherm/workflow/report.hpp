#pragma once
// write_report(): the HTML report of a calibration and/or a run, the one call
// that `report`, `calibrate --report` and `demo` make. It reads the files
// (CSV, or a PX4 ULog's topic read into memory: ulog_topic.hpp),
// compensates the run (eq. (17)), computes τ-averages, bias stability, the
// Allan deviation and the noise parameters, has report::unit_page compose
// the page, draws the figures with gnuplot and writes DIR/index.html with
// the SVGs, their data and scripts beside it. Files appear in DIR only when
// everything succeeded.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/model/gyro_model.hpp"
#include "resotherm/workflow/calibrate.hpp"

namespace resotherm::workflow {

struct ReportColumns {
  std::string time = "time_s";
  std::string freq = "freq_hz";
  std::string rate = "rate_dph";
  std::string chamber_temp = "chamber_temp_c";  // chamber log only
  // Optional columns of the run, used when present: the case sensor, and the
  // simulator's truth (resonator temperature, true bias) for the ideal
  // compensation. Empty: looked up under the usual names.
  std::string case_temp;
  std::string true_temp;
  std::string true_bias;
};

struct ReportRequest {
  std::string model_path;    // MODEL.json (required unless `model` is given)
  std::optional<model::GyroModel> model;  // the model itself (calibrate --report); wins over model_path
  std::string chamber_path;  // chamber log: thermometer and bias figures (optional)
  std::string run_path;      // a run to compensate: time series, stability, ADEV (optional)
  std::string delimiter;     // of both logs: "" detected (sep= line, header), or , ; tab |
  // With PX4 ULogs as chamber_path or run_path: the topic instance read
  // from each. Their time column is `timestamp` (that of both logs, then)
  // unless time_col_given (columns.time then names it), read in s from
  // PX4's µs.
  std::string topic;
  bool time_col_given = false;
  ReportColumns columns;
  // Bias polynomials for the comparison, in ascending powers of the
  // temperature each uses (empty: the model's own, driven by that
  // temperature): one fitted against the case sensor, one against the true
  // resonator temperature (a simulated run; then it is preferred to the
  // true-bias column).
  std::vector<double> case_bias_coefficients;
  std::vector<double> ideal_bias_coefficients;
  double tau_s = 10.0;                  // τ of the averages and of bias stability, s
  std::string rate_unit;                // unit of the rate column; empty: the model's, or °/h for *_dph
  std::string title = "resotherm report";
  // Acceptance limits (io/limits_file.hpp JSON; empty: none): a verdict per
  // quantity at the top of the report. Names: limit_quantities().
  std::string limits_path;
  // Statistics drawn on the stability figure, by analysis::name ("oadev",
  // "mdev", ...); empty: oadev. An unknown name is a RequestError.
  std::vector<std::string> statistics;
  std::vector<std::string> commands;    // shell commands that reproduce the report
  // Called now and then while the run is read (label, bytes done, bytes in
  // all; done == total at the end), e.g. to draw a progress bar. May be empty.
  std::function<void(const std::string& label, std::uint64_t done, std::uint64_t total)> progress;
};

struct ReportSummary {
  std::filesystem::path index;   // DIR/index.html
  std::size_t figures = 0;
  std::size_t run_samples = 0;
  double stability_before = 0.0;  // bias stability at tau_s, the rate's unit (run only)
  double stability_after = 0.0;
  double tau_s = 0.0;
  std::string rate_unit;
  // Against --limits: one line per quantity, "PASS …", "FAIL …" or "NOT MEASURED …".
  std::vector<std::string> verdicts;
  std::size_t limits_failed = 0;
};

// The quantities a limits file may name, with what each is.
struct LimitQuantity {
  const char* name;
  const char* meaning;
};
const std::vector<LimitQuantity>& limit_quantities();

ReportSummary write_report(const ReportRequest& request, const std::filesystem::path& out_dir);

// "report: DIR/index.html (5 figures; run of N samples, bias stability ...)".
std::string report_summary_text(const ReportSummary& summary);

}  // namespace resotherm::workflow
