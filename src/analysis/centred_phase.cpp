#include "resotherm/analysis/centred_phase.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>

#include "parallel_for.hpp"
#include "phase_sums.hpp"

#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

constexpr std::size_t block = 256;

// Σ (y_i − shift), i in [b0, b1), in blocks: four double lanes within a
// block, blocks added in long double, so the rounding stays that of a
// 256-term sum.
long double shifted_sum(const double* y, std::size_t b0, std::size_t b1, double shift) {
  long double total = 0.0L;
  for (std::size_t b = b0; b < b1; b += block) {
    const std::size_t e = std::min(b1, b + block);
    double lane[4] = {0, 0, 0, 0};
    std::size_t i = b;
    for (; i + 4 <= e; i += 4)
      for (std::size_t l = 0; l < 4; ++l) lane[l] += y[i + l] - shift;
    for (; i < e; ++i) lane[0] += y[i] - shift;
    total += (static_cast<long double>(lane[0]) + lane[1]) + (static_cast<long double>(lane[2]) + lane[3]);
  }
  return total;
}

// A shift on the scale of the data: the mean of ≤ 1024 evenly spaced
// samples. Σ(y_i − shift) then has terms the size of the data's spread
// about its mean (not of the mean), so shift + Σ(y_i − shift)/N is right to
// ~1e-16 of the spread however large the mean: what a first full pass for a
// rough mean gave before, at the cost of 1024 reads.
double shift_near_mean(const double* y, std::size_t n) {
  const std::size_t step = std::max<std::size_t>(1, n / 1024);
  long double s = 0.0L;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; i += step, ++count) s += y[i];
  return static_cast<double>(s / static_cast<long double>(count));
}

// out[k] = base + Σ_{k0≤i<k}(in_i − ȳ) for k in [k0, k1) (k0 a multiple of
// the block); returns the base at k1. ȳ = mean_hi + mean_lo (double-double).
// Within a block the running sum is a short double sum from the block's
// start (small: the data are centred); the block bases carry on in long
// double, so no digit is lost to the record's length. Each block is done
// in four interleaved chains of 64 (each started from the totals of the
// quarters before it) rather than one serial add chain. `in` may be `out`
// (every slot is read before it is written).
long double running_sum(const double* in, double* out, std::size_t k0, std::size_t k1, long double base,
                        double mean_hi, double mean_lo) {
  constexpr std::size_t lanes = 4, quarter = block / lanes;
  std::size_t b = k0;
  for (; b + block <= k1; b += block) {
    double term[block];
    double total[lanes] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < block; ++i) term[i] = (in[b + i] - mean_hi) - mean_lo;
    for (std::size_t i = 0; i < quarter; ++i)
      for (std::size_t c = 0; c < lanes; ++c) total[c] += term[c * quarter + i];
    double local[lanes] = {0, total[0], total[0] + total[1], total[0] + total[1] + total[2]};
    const double base_d = static_cast<double>(base);
    for (std::size_t i = 0; i < quarter; ++i)
      for (std::size_t c = 0; c < lanes; ++c) {
        out[b + c * quarter + i] = base_d + local[c];
        local[c] += term[c * quarter + i];
      }
    base += (static_cast<long double>(total[0]) + total[1]) + (static_cast<long double>(total[2]) + total[3]);
  }
  if (b < k1) {  // the record's last, partial block: one chain
    const double base_d = static_cast<double>(base);
    double local = 0.0;
    for (std::size_t k = b; k < k1; ++k) {
      const double next = in[k];
      out[k] = base_d + local;
      local += (next - mean_hi) - mean_lo;
    }
    base += local;
  }
  return base;
}

// sums[0..n] from y[0..n) (NIST SP 1065 eq. (5) with the mean removed):
// out must have n + 1 slots and may be `in`. Long records in parts, one
// per thread: first each part's Σ(y − shift), which give the mean and the
// long-double base every part's running sum starts from; then the parts'
// running sums side by side. Returns ȳ.
double centre(const double* in, double* out, std::size_t n) {
  const unsigned parts = detail::threads_for_samples(n);
  std::vector<std::size_t> start(parts + 1);
  for (unsigned t = 0; t <= parts; ++t) start[t] = t == parts ? n : n / parts * t / block * block;
  const double shift = shift_near_mean(in, n);
  std::vector<long double> part_sum(parts);
  detail::parallel_for(parts, parts, [&](std::size_t t) {
    part_sum[t] = shifted_sum(in, start[t], start[t + 1], shift);
  });
  long double total = 0.0L;
  for (long double s : part_sum) total += s;
  const long double correction = total / static_cast<long double>(n);  // ȳ − shift
  // ȳ = mean_hi + mean_lo, without rounding shift + correction to long
  // double first (shift − mean_hi is exact: two doubles within a factor 2).
  const double mean_hi = static_cast<double>(shift + correction);
  const double mean_lo = static_cast<double>((shift - mean_hi) + correction);
  // Part t starts at Σ_{i<start[t]}(y_i − ȳ) = Σ_{i<start[t]}(y_i − shift) − start[t]·(ȳ − shift).
  std::vector<long double> base(parts + 1, 0.0L);
  for (unsigned t = 0; t < parts; ++t)
    base[t + 1] = base[t] + part_sum[t] - static_cast<long double>(start[t + 1] - start[t]) * correction;
  detail::parallel_for(parts, parts, [&](std::size_t t) {
    const long double end = running_sum(in, out, start[t], start[t + 1], base[t], mean_hi, mean_lo);
    if (t + 1 == parts) out[n] = static_cast<double>(end);
  });
  return mean_hi;
}

void check(std::size_t n, double tau0_s) {
  if (!(tau0_s > 0.0)) throw DataError("sample interval tau0 must be > 0 s");
  if (n == 0) throw DataError("no samples");
}

// Long records: ask for 2 MiB pages before the first touch (thousands fewer
// page faults, the larger part of the time on a busy machine).
void huge_page_hint(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t huge = std::uintptr_t{1} << 21;
  const auto p = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t a = (p + huge - 1) & ~(huge - 1);
  const std::uintptr_t e = (p + bytes) & ~(huge - 1);
  if (e > a) ::madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
}

}  // namespace

CentredPhase centred_phase(std::span<const double> y, double tau0_s) {
  check(y.size(), tau0_s);
  CentredPhase p;
  p.tau0_s = tau0_s;
  p.sums.reserve(y.size() + 1);
  huge_page_hint(p.sums.data(), (y.size() + 1) * sizeof(double));
  p.sums.resize(y.size() + 1);
  p.mean = centre(y.data(), p.sums.data(), y.size());
  return p;
}

CentredPhase centred_phase(std::vector<double>&& y, double tau0_s) {
  check(y.size(), tau0_s);
  CentredPhase p;
  p.tau0_s = tau0_s;
  const std::size_t n = y.size();
  y.push_back(0.0);  // slot n; in place: sums[k] overwrites y_k once read
  p.mean = centre(y.data(), y.data(), n);
  p.sums = std::move(y);
  return p;
}

namespace detail {

double phase_sums(std::span<const double> x, double tau0_s, double* out) {
  const std::size_t n = x.size() - 1;
  const PhaseSum s(x, tau0_s);
  // k as block base + int offset (both exact): the loop vectorises (an int
  // converts to double in one instruction, a size_t does not before AVX-512).
  constexpr std::size_t k_block = 4096;
  for (std::size_t b = 0; b <= n; b += k_block) {
    const int len = static_cast<int>(std::min(k_block, n + 1 - b));
    const double kb = static_cast<double>(b);
    const double* xb = x.data() + b;
    double* ob = out + b;
    for (int j = 0; j < len; ++j) ob[j] = s(xb[j], kb + static_cast<double>(j));
  }
  return s.mean;
}

}  // namespace detail

CentredPhase centred_phase_of_phase(std::span<const double> x, double tau0_s, std::vector<double>&& storage) {
  if (x.size() < 2) throw DataError("phase data needs at least 2 points");
  check(x.size() - 1, tau0_s);
  CentredPhase p;
  p.tau0_s = tau0_s;
  p.sums = std::move(storage);
  p.sums.resize(x.size());  // no memset when the storage already had this size
  p.mean = detail::phase_sums(x, tau0_s, p.sums.data());
  return p;
}

}  // namespace resotherm::analysis
