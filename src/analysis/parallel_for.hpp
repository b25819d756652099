#pragma once
// Internal to the analysis module: the one thread helper its long loops
// share (no global state: threads are started and joined per call).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace resotherm::analysis::detail {

// Runs job(i) for i = 0..count-1 on `threads` threads (the caller's among
// them), each taking the next i not yet taken.
template <class Job>
void parallel_for(std::size_t count, unsigned threads, Job job) {
  if (threads <= 1 || count <= 1) {
    for (std::size_t i = 0; i < count; ++i) job(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) job(i);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads && t < count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
}

// The threads a caller asked for, 0 meaning one per hardware thread.
inline unsigned default_threads(unsigned requested) {
  return requested ? requested : std::max(1u, std::thread::hardware_concurrency());
}

// Per-τ sums over ranges of terms, one set of threads for every τ: τ k's
// count[k] terms are cut into ranges of range(k) terms (≥ 1), job (k, i0,
// i1) returns a range's sum, and each τ's are added in range order, so the
// sums do not depend on the thread count (or on the other τ asked for).
template <class Range, class Job>
std::vector<long double> sums_over_ranges(const std::vector<std::size_t>& count, Range range, unsigned threads,
                                          Job job) {
  struct Piece {
    std::size_t k, i0, i1;
  };
  std::vector<Piece> pieces;
  for (std::size_t k = 0; k < count.size(); ++k)
    for (std::size_t i0 = 0, r = range(k); i0 < count[k]; i0 += r) pieces.push_back({k, i0, std::min(count[k], i0 + r)});
  std::vector<long double> part(pieces.size());
  parallel_for(pieces.size(), threads, [&](std::size_t j) { part[j] = job(pieces[j].k, pieces[j].i0, pieces[j].i1); });
  std::vector<long double> total(count.size(), 0.0L);
  for (std::size_t j = 0; j < pieces.size(); ++j) total[pieces[j].k] += part[j];
  return total;
}

// The lag-product sums (theo1_lag_sums.hpp, subsequence_lag_sums.hpp) deal
// their groups of lags to this many fixed stripes (group g to stripe
// g mod lag_stripes), each with its own partial sums, added in stripe order:
// the same bits for any thread count, and up to 8 threads kept busy.
inline constexpr std::size_t lag_stripes = 8;

// Threads for one pass over n samples: a single one below 2^18 samples
// (starting a thread costs ~50 µs, as much as such a pass), else one per
// hardware thread, each given at least 2^17 samples.
inline unsigned threads_for_samples(std::size_t n) {
  constexpr std::size_t parallel_from = std::size_t{1} << 18;
  if (n < parallel_from) return 1;
  return static_cast<unsigned>(std::min<std::size_t>(default_threads(0), n >> 17));
}

// Threads for `terms` terms of a statistic's sums when the caller asked for
// `requested` (0: the default): one below 2^22 terms (~2 ms of work, where
// starting and joining threads costs more CPU than it saves wall), else the
// hardware's; an explicit request is kept.
inline unsigned threads_for_terms(unsigned requested, std::size_t terms) {
  if (requested) return requested;
  return terms < (std::size_t{1} << 22) ? 1 : default_threads(0);
}

}  // namespace resotherm::analysis::detail
