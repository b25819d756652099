#include "structure_selection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cell_fit.hpp"

namespace resotherm::calib::detail {

namespace {

struct Scored {
  double score = HUGE_VAL;
  int order = 0, sf = -1, params = 0;
  double tau = 0;
  std::vector<double> fold_mse;  // per held-out block (NaN: not scored)
};

// The CV residual of one structure over the held-out blocks (NaN when a
// block's fit fails or no window is scored); fold_mse per block.
double cross_validate(const BinnedLog& log, const std::vector<std::vector<BinCell>>& train,
                      const std::vector<double>& wr, const std::vector<double>& fold_lo,
                      const std::vector<double>& fold_hi, int m, int sf, double tau, double c, double h,
                      bool few_temperatures, std::vector<double>& fold_mse) {
  const std::size_t folds = log.folds();
  const auto& windows = log.windows();
  double ss = 0;
  std::size_t count = 0;
  fold_mse.assign(folds, NAN);
  for (std::size_t f = 0; f < folds; ++f) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (std::size_t g = 0; g < folds; ++g)
      if (g != f) lo = std::min(lo, fold_lo[g]), hi = std::max(hi, fold_hi[g]);
    bool any = false;
    for (const auto& wd : windows) any |= wd.fold == f && wd.x >= lo && wd.x <= hi;
    if (!any) continue;
    const CellFit fit = fit_cells(train[f], m, tau > 0, sf, c, h, few_temperatures);
    if (!fit.ok) return NAN;
    double fs = 0;
    std::size_t fc = 0;
    for (std::size_t k = 0; k < windows.size(); ++k) {
      const Window& wd = windows[k];
      if (wd.fold != f || wd.x < lo || wd.x > hi) continue;
      const double e = wd.y - predict_cell(fit, m, tau > 0, sf, wd.x, wr[k], wd.ref);
      fs += e * e, ++fc;
    }
    ss += fs, count += fc;
    if (fc > 0) fold_mse[f] = fs / static_cast<double>(fc);
  }
  return count > 0 ? std::sqrt(ss / static_cast<double>(count)) : NAN;
}

// The simplest one (fewest coefficients, then the lowest score) that the
// best does not beat beyond the blocks' scatter: within cv_tolerance of it,
// or a paired gain over the held-out blocks under one standard error of its
// mean (the one-SE rule, Hastie, Tibshirani & Friedman, ESL §7.10, on paired
// block errors). Slow correlated noise (bias instability over a whole ramp)
// favours an extra term on a few blocks only (measured: a τ = 1920 s term on
// the rate-table log, gain 1.7 SE over a quadratic SF with it; 0.4 SE
// without).
Scored pick_structure(const std::vector<Scored>& scored, std::size_t folds, double cv_tolerance) {
  auto indistinct = [&](const Scored& simple, const Scored& best) {
    if (simple.score <= best.score * (1 + cv_tolerance)) return true;
    std::vector<double> g;
    for (std::size_t f = 0; f < folds; ++f)
      if (std::isfinite(simple.fold_mse[f]) && std::isfinite(best.fold_mse[f])) g.push_back(simple.fold_mse[f] - best.fold_mse[f]);
    if (g.size() < 3) return false;
    const double k = static_cast<double>(g.size());
    const double mean = std::accumulate(g.begin(), g.end(), 0.0) / k;
    double var = 0;
    for (double v : g) var += (v - mean) * (v - mean);
    return mean <= 1.0 * std::sqrt(var / (k - 1) / k);
  };
  const Scored best = *std::min_element(scored.begin(), scored.end(), [](const Scored& p, const Scored& q) { return p.score < q.score; });
  Scored pick = best;
  for (const Scored& b : scored)
    if ((b.params < pick.params || (b.params == pick.params && b.score < pick.score)) && indistinct(b, best)) pick = b;
  return pick;
}

}  // namespace

StructureChoice select_structure(BinnedLog& log, const CellSet& plain, const Candidates& candidates, double c,
                                 double h, bool few_temperatures, const SeriesOptions& o,
                                 std::vector<StructureScore>& scores) {
  const std::size_t folds = log.folds();
  std::vector<double> fold_lo, fold_hi;
  log.fold_ranges(fold_lo, fold_hi);
  std::vector<Scored> scored;
  for (double tau : candidates.taus) {
    const CellSet s = tau > 0 ? log.build(tau, log.t0() + 3.0 * tau) : plain;  // leaves r of τ (tau > 0)
    const std::vector<double> wr = tau > 0 ? log.window_rates() : std::vector<double>(log.windows().size(), 0.0);
    std::vector<std::vector<BinCell>> train(folds);
    for (std::size_t f = 0; f < folds; ++f) train[f] = log.cells_of(s, f);
    for (int sf : candidates.sf_orders)
      for (int m : candidates.orders) {
        std::vector<double> fold_mse;
        const double cv = cross_validate(log, train, wr, fold_lo, fold_hi, m, sf, tau, c, h, few_temperatures, fold_mse);
        scores.push_back({m, sf, tau, cv});
        if (std::isfinite(cv)) scored.push_back({cv, m, sf, m + 1 + (tau > 0) + (sf >= 0 ? sf + 1 : 0), tau, fold_mse});
      }
  }
  StructureChoice choice;
  if (!scored.empty()) {
    const Scored pick = pick_structure(scored, folds, o.cv_tolerance);
    choice.order = pick.order, choice.sf = pick.sf, choice.tau = pick.tau, choice.score = pick.score;
    choice.scored = true;
  } else {
    // Too few windows to cross-validate (a short log): the simplest structure.
    choice.order = candidates.orders.front(), choice.sf = candidates.sf_orders.front();
    choice.tau = candidates.taus.front();
  }
  return choice;
}

}  // namespace resotherm::calib::detail
