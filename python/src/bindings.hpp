#pragma once
// The parts of the _resotherm module (one function per source file).
#include <pybind11/pybind11.h>

#include <string>

#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/core/rate_unit.hpp"

namespace resotherm::python {

void add_analysis(pybind11::module_& m);
void add_model(pybind11::module_& m);
void add_workflow(pybind11::module_& m);

// analysis::Statistic by its name; ValueError listing the names otherwise.
analysis::Statistic parse_statistic(const std::string& text);
// IEEE 952 readings under their unit-carrying names (u = the rate's unit;
// deg_per_h adds the °-based ones).
pybind11::dict noise_parameters_dict(const analysis::NoiseParameters& p, core::RateUnit unit);

}  // namespace resotherm::python
