#pragma once
// Least squares on the columns of a CSV file or a ULog topic (docs/cli-contract.md): one x gives a polynomial of the
// given order (or the order chosen by F-tests), several x a linear fit.
// Coefficients in plain powers / original units, intercept first. What
// `resotherm fit` runs.
#include <optional>
#include <string>
#include <vector>

#include "resotherm/fit/least_squares.hpp"
#include "resotherm/fit/order_selection.hpp"
#include "resotherm/workflow/log_record.hpp"

namespace resotherm::workflow {

struct FitRequest {
  std::string input;           // CSV, "-" = stdin, or a PX4 ULog (with topic)
  std::string topic;           // --topic: the ULog's topic instance (topic_option.hpp)
  std::string delimiter;       // --delimiter: "" detected (sep= line, header), or , ; tab |
  std::vector<std::string> x;  // one column: polynomial; several: linear in each (an entry may list
                               // several, "a,b": split by set_fit_order, workflow::column_names)
  std::string y;
  int order = 1;               // polynomial order (one x); resolved when auto_order
  bool auto_order = false;     // choose the order 1..4 by nested F-tests (one x, with intercept)
  bool no_intercept = false;
};

struct FitReport {
  FitRequest request;          // order resolved
  bool polynomial = true;
  fit::FitResult result;
  std::vector<std::string> terms;  // "1", "x", "x^2", ... or the x column names
  std::optional<fit::OrderSelection> selection;
};

// Above NIST's hardest polynomial (Filip, order 10) with room to spare; a
// huge order would size the design matrix before failing.
inline constexpr int max_fit_order = 20;

// Sets request.order (or auto_order) from `order_text`, "N" or "auto", and
// checks the request before any work: RequestError ("fit: ...") for no x, y
// among the x, an order below the intercept's or above max_fit_order, auto
// with several x or without an intercept.
void set_fit_order(FitRequest& request, const std::string& order_text);

// Reads the columns (a CSV file, or a ULog topic: read_ulog_topic) and fits
// them. Throws io::DataError for bad data or a fit that fails (rank
// deficiency names the dependent terms), RequestError for a topic without
// a ULog.
FitReport fit_columns(const FitRequest& request);
// The run half: the fit of columns of a log in memory (request.input and
// topic unused; the report's input is the log's source, "log.ulg: topic
// sensor_gyro:0").
FitReport fit_columns(const FitRequest& request, const LogRecord& log);

// The JSON document (coefficients, std_errors, residual_sd, r_squared, ...), newline-terminated.
std::string fit_json(const FitReport& report);
// The readable table.
std::string fit_text(const FitReport& report);

// `resotherm fit` after its options: set_fit_order, fit_columns, and the
// JSON or the table.
std::string fit_output(FitRequest request, const std::string& order_text, bool json);

}  // namespace resotherm::workflow
