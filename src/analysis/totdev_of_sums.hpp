#pragma once
// Internal to the analysis module: totdev (NIST SP 1065 eq. (25)) of sums
// S (or x/τ0: the reflections and second differences are blind to S's
// line), for total_deviation.cpp and for phase_deviation from phase data.
#include <cstddef>

#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis::detail {

// c[0 .. n_phase) holds S, every r.m ≤ n_phase − 1; r.deviation is filled
// (r's frame: result_frame). The reflections x*_{−j}, x*_{N+j} are formed
// where they are read, not stored.
void totdev_of_sums(const double* c, std::size_t n_phase, DeviationResult& r, unsigned threads_in);

}  // namespace resotherm::analysis::detail
