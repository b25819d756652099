#pragma once
// `resotherm export --format c`: the model as C99 firmware, NAME.h and NAME.c.
// No heap, no libm, no recursion, no globals that change: straight-line code
// with the coefficients as literals (%.17g for double, %.9g + f for float,
// both round-trip exactly). Entry points (NAME = prefix, P = its upper case):
//   kinds frequency, none:  P_FREQ_REF_HZ, P_FREQ_MIN_HZ, P_FREQ_MAX_HZ,
//     float  NAME_compensate_f32(float freq_offset_hz, float rate)   u = f − P_FREQ_REF_HZ
//     double NAME_compensate_f64(double freq_hz, double rate)        = resotherm compensate
//     int    NAME_in_range_f32(float freq_offset_hz), NAME_in_range_f64(double freq_hz)
//   kind sensor: the same with _sensor_ and the die temperature in °C
//     (P_TEMP_REF_C, P_TEMP_MIN_C, P_TEMP_MAX_C);
//   with a rate term: NAME_state_f32/NAME_state_f64 (caller-owned), NAME_state_init_f32/f64
//     (sample interval dt_s), NAME_compensate_step_f32/f64 (the stateless entry points take r = 0).
// The float entry point evaluates the re-expansion of float_reexpansion.hpp;
// the double one the operations of reference_paths.hpp.
#include <string>

#include "resotherm/firmware/export_model.hpp"
#include "resotherm/firmware/reference_paths.hpp"

namespace resotherm::firmware {

struct CExportOptions {
  std::string prefix = "resotherm_model";  // a C identifier; names files, functions and macros
  std::string generator = "resotherm";     // named in the header comment (with its version)
  std::size_t sweep_points = std::size_t{1} << 22;  // float error sweep over the calibrated range
};

struct CExport {
  std::string header_name;  // NAME.h
  std::string header;
  std::string source_name;  // NAME.c
  std::string source;
  FloatErrorReport float_error;  // printed by `export`, written in the header comment
};

// [A-Za-z_][A-Za-z0-9_]*: what CExportOptions::prefix must be.
bool is_c_identifier(const std::string& s);

// Throws ExportError for a prefix that is not a C identifier or a model that
// does not validate.
CExport export_c(const ExportModel& model, const CExportOptions& options = {});

// Literals that read back to the same value: %.17g / %.9g + 'f', with ".0" added
// where the digits alone would be an integer.
std::string c_double_literal(double v);
std::string c_float_literal(float v);

}  // namespace resotherm::firmware
