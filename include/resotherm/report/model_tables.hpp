#pragma once
// The unit report's tables of the model itself (MODEL.json): its terms with
// their standard errors, the fit quality of the calibration, every axis side
// by side, and the provenance facts of the page's header.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "resotherm/model/gyro_model.hpp"
#include "resotherm/report/html_report.hpp"

namespace resotherm::report {

// The axis' name, else its rate column, else its 1-based index.
std::string axis_label(const model::AxisModel& axis, std::size_t index);

// Thermometer, bias, lags, dT/dt and scale-factor terms, with units.
Table model_table(const model::AxisModel& axis, const std::string& unit);

// The fit-quality figures of the calibration, where the model carries them,
// and what the robust rule left out of the fit (provenance options
// `outliers`, `outlier_rule`), where recorded; nullopt when there is none.
std::optional<Table> quality_table(const model::AxisModel& axis, const std::string& unit,
                                   const model::Provenance& provenance);

// Every axis side by side: the numbers to compare across axes.
Section axes_section(const model::GyroModel& model, const std::string& unit);

// The header: where the model came from (model::Provenance, where recorded).
std::vector<std::pair<std::string, std::string>> provenance_facts(const model::GyroModel& model);

}  // namespace resotherm::report
