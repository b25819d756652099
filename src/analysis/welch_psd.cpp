#include "resotherm/analysis/welch_psd.hpp"

#include <fftw3.h>

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>

#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

struct FftwFree {
  void operator()(void* p) const noexcept { fftw_free(p); }
};

std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

PowerSpectrum welch_psd(std::span<const double> y, double rate_hz, const WelchOptions& options) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw DataError("welch_psd: the rate must be positive");
  std::size_t l = options.segment;
  if (l == 0) {
    l = 16;
    while (2 * l <= y.size() / 8) l *= 2;
  }
  if (l < 4) throw RequestError("welch_psd: a segment needs at least 4 samples");
  if (l > y.size()) throw DataError("welch_psd: the segment is longer than the record");
  const std::size_t step = l / 2;
  const std::size_t bins = l / 2 + 1;
  std::vector<double> w(l);
  double w2 = 0;
  for (std::size_t i = 0; i < l; ++i) {
    // Periodic Hann (the DFT-even form, as scipy.signal.welch's default).
    w[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(l));
    w2 += w[i] * w[i];
  }
  std::unique_ptr<double[], FftwFree> in(fftw_alloc_real(l));
  std::unique_ptr<fftw_complex[], FftwFree> out(fftw_alloc_complex(bins));
  if (!in || !out) throw std::bad_alloc();
  fftw_plan plan;
  {
    std::lock_guard lock(planner_mutex());
    plan = fftw_plan_dft_r2c_1d(static_cast<int>(l), in.get(), out.get(), FFTW_ESTIMATE);
  }
  if (plan == nullptr) throw Error("welch_psd: FFTW planning failed");
  PowerSpectrum s;
  s.segment = l;
  s.resolution_hz = rate_hz / static_cast<double>(l);
  s.psd.assign(bins, 0.0);
  for (std::size_t start = 0; start + l <= y.size(); start += step) {
    double mean = 0;
    for (std::size_t i = 0; i < l; ++i) mean += y[start + i];
    mean /= static_cast<double>(l);
    for (std::size_t i = 0; i < l; ++i) in[i] = (y[start + i] - mean) * w[i];
    fftw_execute(plan);
    for (std::size_t k = 0; k < bins; ++k) s.psd[k] += out[k][0] * out[k][0] + out[k][1] * out[k][1];
    ++s.segments;
  }
  {
    std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(plan);
  }
  const double scale = 1.0 / (rate_hz * w2 * static_cast<double>(s.segments));
  s.frequency_hz.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const bool edge = k == 0 || (l % 2 == 0 && k == bins - 1);
    s.psd[k] *= (edge ? 1.0 : 2.0) * scale;
    s.frequency_hz[k] = static_cast<double>(k) * s.resolution_hz;
  }
  return s;
}

double white_density(const PowerSpectrum& s, double lo_hz, double hi_hz) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.psd.size(); ++k)
    if (s.frequency_hz[k] >= lo_hz && s.frequency_hz[k] <= hi_hz) sum += s.psd[k], ++n;
  return n ? std::sqrt(sum / static_cast<double>(n) / 2) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace resotherm::analysis
