#pragma once
// Internal to the analysis module: totdev (NIST SP 1065 eq. (25)) of sums
// already in place in a padded array, for callers that form them there
// (total_deviation.hpp from S, phase_deviation from phase data).
#include <cstddef>

#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis::detail {

// e[pad .. pad + n_phase) holds S (or x/τ0: the reflections and second
// differences are blind to S's line), e has n_phase + 2·pad entries, pad ≥
// every r.m; the reflections x*_{−j}, x*_{N+j} are written into the pads and
// r.deviation filled (r's frame: result_frame).
void totdev_of_padded(double* e, std::size_t n_phase, std::size_t pad, DeviationResult& r, unsigned threads_in);

}  // namespace resotherm::analysis::detail
