#pragma once
// Bias and bias stability of a rate record (GJB 2426A style): the mean, and
// the 1σ (n−1) scatter of the means of consecutive non-overlapping τ
// windows. What `resotherm stability` runs.
#include <string>

#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/workflow/rate_record.hpp"

namespace resotherm::workflow {

struct StabilityAssessment {
  RateRecord record;  // without its samples
  analysis::BiasStability result;
};

// The record read by read_rate_input (a CSV file or a ULog topic). Throws
// io::DataError (bad data, too few windows) or RequestError.
StabilityAssessment assess_stability(const RateSource& source, double tau_s);
// The same on a record already read (read_rate_input, rate_records): the
// run half of assess_stability. Throws io::DataError.
StabilityAssessment assess_stability(RateRecord record, double tau_s);

// The JSON document (keys mean, stability, tau_s, n_windows, units, ...), newline-terminated.
std::string stability_json(const StabilityAssessment& s);
// The readable lines.
std::string stability_text(const StabilityAssessment& s);

}  // namespace resotherm::workflow
