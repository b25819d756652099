#pragma once
// Which averaging times τ = m·τ0 a deviation is evaluated at.
#include <cstddef>
#include <string_view>
#include <vector>

#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

enum class TauGrid {
  octave,  // m = 1, 2, 4, 8, … (Stable32 "octave"; the default)
  decade,  // m = 1, 2, 4, 10, 20, 40, 100, … (Stable32 "decade")
  dense,   // log-spaced, per_decade values of m per decade, rounded, distinct
  all,     // every m = 1, 2, 3, …
  list     // the τ values given in tau_s
};

struct TauSpec {
  TauGrid grid = TauGrid::octave;
  int per_decade = 10;         // dense only: points per decade, ≥ 1
  std::vector<double> tau_s;   // list only: τ values, s (rounded to m·τ0)
};

// Parses "octave", "decade", "dense", "dense:N" (N per decade), "all", or a
// comma-separated list of τ in seconds ("1,10,100"). RequestError
// with a readable message otherwise.
TauSpec parse_tau_spec(std::string_view text);

// How far the averaging factors go where NIST SP 1065 / Stable32 and
// allantools part ways (every other statistic is the same under both):
//   standard  totdev m ≤ N/2 (SP 1065 §5.2.11, Stable32's stop ratio 2),
//             theo1 even m ≥ 10 (§5.2.15, Stable32);
//   extended  as far as the estimators are defined (allantools): totdev
//             m ≤ N (the reflections of eq. (25) have N points each side),
//             theo1 every even m ≥ 2.
// The generated grids (grid_limit, averaging_factors) are the standard ones.
enum class Reach { standard, extended };

// Terms the statistic sums at averaging factor m for N rate samples
// (Stable32's '#'); 0 where it cannot be computed:
//   adev ⌊N/m⌋ − 1, oadev N − 2m + 1, mdev/tdev N − 3m + 2, hdev ⌊N/m⌋ − 2,
//   ohdev N − 3m + 1, pdev N − 2m + 1, mtie/tierms N + 1 − m (windows of
//   the N + 1 phase points), totdev N − 1 (m ≤ N/2), mtotdev/ttotdev
//   N − 3m + 2, htotdev N − 3m + 1, theo1 (N + 1 − m)·m/2 (m even, 10 ≤ m ≤ N;
//   extended reach: 2 ≤ m ≤ N), gradev without gaps as oadev (with gaps the
//   result counts the terms it found: gap_resistant_deviation.hpp).
std::size_t n_terms(Statistic stat, std::size_t n_samples, std::size_t m, Reach reach = Reach::standard) noexcept;

// Largest m with at least one term.
std::size_t max_averaging_factor(Statistic stat, std::size_t n_samples, Reach reach = Reach::standard) noexcept;

// Largest m the generated grids (octave, decade, dense, all) go to: ⌊N/4⌋
// (as Stable32's octave tables do), and never past max_averaging_factor;
// the total family and Thêo1 go to max_averaging_factor (as Stable32's do).
// Thêo1's grids keep even m ≥ 10 (an odd m of the grid taken as m + 1), and
// a listed τ must be 0.75·m·τ0 with such an m.
std::size_t grid_limit(Statistic stat, std::size_t n_samples) noexcept;

// The averaging factors, ascending and distinct. For a list, each τ is
// rounded to the nearest m = τ/τ0, ties to even (as allantools does, by
// numpy.round; off_grid_taus names
// the ones that moved); a τ that rounds to m = 0, needs more samples than
// there are, or (theo1) is not 0.75·m·τ0 with an allowed m after rounding is
// a DataError naming it (the record cannot give that τ).
std::vector<std::size_t> averaging_factors(const TauSpec& spec, Statistic stat,
                                           std::size_t n_samples, double tau0_s);

// The listed τ that are off the sample grid by more than 1e-6 relative, and
// the τ = m·τ0 (theo1: 0.75·m·τ0) each was rounded to: for a note.
struct RoundedTau {
  double asked_s = 0, used_s = 0;
};
std::vector<RoundedTau> off_grid_taus(const TauSpec& spec, Statistic stat, double tau0_s);

}  // namespace resotherm::analysis
