#include "resotherm/workflow/figure_check.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "resotherm/model/rate_unit_label.hpp"

namespace resotherm::workflow {

double rate_scale(const CalibrateRun& run) {
  double scale = 0.0;
  const auto take = [&](double v) {
    if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
  };
  for (const auto& p : run.points) take(p.rate);
  for (const auto& h : run.plateaus.holds) take(h.rate_sd);
  for (const auto& a : run.axes) {
    take(a.noise_sd);
    for (const auto& c : a.cells) take(c.rate);
    for (const auto& p : a.points) take(p.rate);
  }
  return scale;
}

std::string implausible_figure(const CalibrateRun& run, double max_ratio) {
  const std::string unit = model::symbol(run.model.units.rate);
  std::vector<std::pair<std::string, double>> figures;
  figures.emplace_back("bias stability after compensation", run.stability_after);
  for (const auto& a : run.model.axes) {
    const std::string axis = run.model.axes.size() > 1 ? fmt::format(" (axis {})", a.name) : "";
    figures.emplace_back(fmt::format("bias residual sd{}", axis), a.bias.residual_sd);
    figures.emplace_back(fmt::format("bias max residual{}", axis), a.bias.max_residual);
  }
  for (std::size_t i = 0; i < run.axes.size(); ++i) {
    const std::string axis = run.axes.size() > 1 ? fmt::format(" (axis {})", run.model.axes[i].name) : "";
    figures.emplace_back(fmt::format("cross-validated residual{}", axis), run.axes[i].cv_residual);
    figures.emplace_back(fmt::format("in-sample residual{}", axis), run.axes[i].in_sample_residual);
  }
  const double scale = rate_scale(run), bound = max_ratio * scale;
  for (const auto& [what, v] : figures) {
    if (std::isnan(v)) continue;  // unknown, not wrong
    if (!std::isfinite(v)) return fmt::format("{} is not finite ({})", what, v);
    // Without a scale (a log of zeros) only finiteness is checked.
    if (scale > 0.0 && std::abs(v) > bound)
      return fmt::format("{} of {:.6g} {} is beyond {:g}x the log's rate scale ({:.6g} {}): computed through a glitch",
                         what, v, unit, max_ratio, scale, unit);
  }
  return {};
}

}  // namespace resotherm::workflow
