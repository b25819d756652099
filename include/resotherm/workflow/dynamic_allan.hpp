#pragma once
// `resotherm adev --dynamic --window S [--step S]`: the dynamic Allan
// deviation of a rate column (analysis/dynamic_deviation.hpp) as a table
// (one row per window: its centre time and σ at each τ) or JSON, and its
// heat map.
#include <optional>
#include <string>

#include "resotherm/analysis/dynamic_deviation.hpp"
#include "resotherm/report/gnuplot_figure.hpp"
#include "resotherm/workflow/allan_analysis.hpp"

namespace resotherm::workflow {

struct DynamicAllanRequest {
  AllanRequest allan;                // source (one column), stat; kind rate, no missing samples
  double window_s = 0;               // > 0, rounded to whole samples
  std::optional<double> step_s;      // default: half the window
};

struct DynamicAllan {
  DynamicAllanRequest request;
  RateRecord record;  // without its samples
  analysis::DynamicDeviation dynamic;
};

// RequestError for a window or step that is not positive, several columns,
// --kind angle, --missing skip or a statistic other than adev, oadev, mdev,
// hdev, ohdev; io::DataError for a window longer than the record or under
// 8 samples.
DynamicAllan analyse_dynamic_allan(const DynamicAllanRequest& request);
std::string dynamic_allan_text(const DynamicAllan& d);
std::string dynamic_allan_json(const DynamicAllan& d);  // newline-terminated
// The heat map of σ(τ, t) (report::dynamic_deviation_figure; rendered as
// dynamic_adev.svg).
report::Figure dynamic_allan_figure(const DynamicAllan& d);

}  // namespace resotherm::workflow
