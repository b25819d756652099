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
#include "resotherm/io/json_text.hpp"
#include "resotherm/io/model_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace resotherm;
  static int fd = memfd_create("fuzz-model", 0);
  if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) return 0;
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  io::ModelDocument m;
  try {
    m = io::read_model(path);
  } catch (const io::DataError&) {
    return 0;
  }
  (void)io::json_text(io::to_json(m));  // never throws, whatever the strings hold
  try {
    core::Compensator<double> c(io::to_core<double>(m));
    if (std::isfinite(m.freq_min_hz) && std::isfinite(m.freq_max_hz))
      for (double f : {m.freq_min_hz, m.freq_max_hz, 0.5 * (m.freq_min_hz + m.freq_max_hz)})
        if (!std::isfinite(c(f, 0.0).rate)) std::abort();
  } catch (const io::DataError&) {  // more coefficients than the core holds
  }
  return 0;
}
