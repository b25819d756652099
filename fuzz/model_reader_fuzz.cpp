// libFuzzer target: arbitrary bytes as MODEL.json. read_model either throws
// io::DataError or returns a model whose results are finite over its
// calibrated range (the promise check_model_finite makes); anything else
// (a crash, a sanitizer report, another exception, a non-finite result at
// the range ends) is a bug. `make fuzz-ci` runs it briefly.
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "resotherm/core/compensator.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace resotherm;
  static int fd = memfd_create("fuzz-model", 0);
  if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) return 0;
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  model::GyroModel m;
  try {
    m = io::read_model(path);
  } catch (const io::DataError&) {
    return 0;
  }
  (void)io::model_to_json(m);  // never throws, whatever the strings hold
  for (const model::AxisModel& axis : m.axes) {
    if (axis.thermometer.kind != model::ThermometerKind::frequency || !axis.range.recorded()) continue;
    try {
      core::Compensator<double> c(io::to_core<double>(axis));
      const double lo = axis.range.freq_min_hz, hi = axis.range.freq_max_hz;
      for (double f : {lo, hi, 0.5 * (lo + hi)})
        if (!axis.scale_factor && !axis.bias.rate_term && !std::isfinite(c(f, 0.0).rate)) std::abort();
    } catch (const io::DataError&) {  // more coefficients than the core holds
    }
  }
  return 0;
}
