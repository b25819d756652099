#include "resotherm/calib/series_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <numeric>
#include <optional>

#include "binned_log.hpp"
#include "cell_fit.hpp"
#include "axis_result.hpp"
#include "resotherm/fit/least_squares.hpp"
#include "structure_selection.hpp"

namespace resotherm::calib {

namespace {

using detail::BinnedLog;
using detail::CellFit;
using detail::CellSet;
using detail::failed;
using detail::Failure;
using K = core::ThermometerKind;

DirectionResiduals summarise(const std::vector<BinCell>& cells, int dir) {
  DirectionResiduals d;
  double s = 0, ss = 0;
  for (const auto& c : cells)
    if (c.direction == dir) {
      ++d.cells;
      s += c.residual;
      ss += c.residual * c.residual;
      d.max_abs = std::max(d.max_abs, std::abs(c.residual));
    }
  if (d.cells > 0) {
    const double k = static_cast<double>(d.cells);
    d.mean = s / k;
    d.sd = d.cells > 1 ? std::sqrt(std::max(0.0, (ss - k * d.mean * d.mean) / (k - 1))) : 0.0;
  }
  return d;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::optional<Failure> check_input(const SeriesInput& in, K kind) {
  const std::size_t n = in.time_s.size();
  auto sized = [&](std::span<const double> s) { return s.empty() || s.size() == n; };
  if (n < 10 || in.rate.size() != n || !sized(in.chamber_temp_c) || !sized(in.sensor_temp_c) ||
      !sized(in.freq_hz) || !sized(in.ref_rate))
    return Failure{SeriesStatus::bad_input, "the log needs time and rate columns of equal length (at least 10 rows)"};
  if (kind == K::sensor && in.sensor_temp_c.empty())
    return Failure{SeriesStatus::bad_input, "a sensor thermometer needs a temperature column"};
  if (kind != K::sensor && in.freq_hz.empty())
    return Failure{SeriesStatus::bad_input, "this thermometer needs a frequency column"};
  if (kind == K::frequency && in.chamber_temp_c.empty())
    return Failure{SeriesStatus::bad_input,
                   "the frequency as thermometer needs a reference temperature column (or use a sensor thermometer, "
                   "or no reference)"};
  return std::nullopt;
}

// Glitched samples (outlier_rejection.hpp) in every column the fit reads:
// flagged in `bad` (left out of the cells); in the thermometer's columns
// replaced by the interpolation of their neighbours (into `repaired`, which
// `in` then points at), so the lag fit, the plateaus and the rate estimator
// do not see them.
std::optional<Failure> repair_glitches(SeriesInput& in, const OutlierOptions& oo, AxisCalibration& a,
                                       std::vector<char>& bad, std::vector<std::vector<double>>& repaired) {
  const std::size_t n = in.time_s.size();
  bad.assign(n, 0);
  repaired.reserve(3);
  auto scan = [&](std::span<const double>& col, std::size_t& count, bool repair, std::span<const double> minus = {}) {
    if (col.empty()) return;
    OutlierScan s;
    if (minus.empty()) {
      s = scan_outliers(col, oo, in.time_s);
    } else {
      std::vector<double> d(n);
      for (std::size_t i = 0; i < n; ++i) d[i] = col[i] - minus[i];
      s = scan_outliers(d, oo, in.time_s);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (s.flagged[i]) bad[i] = 1;
    count += s.count();
    if (repair && s.count() > 0) {
      repaired.emplace_back(col.begin(), col.end());
      interpolate_flagged(repaired.back(), s.flagged);
      col = repaired.back();
    }
  };
  scan(in.rate, a.outliers.rate, true, in.ref_rate);
  scan(in.freq_hz, a.outliers.freq, true);
  scan(in.chamber_temp_c, a.outliers.temperature, true);
  scan(in.sensor_temp_c, a.outliers.temperature, true);
  a.outliers.rows = static_cast<std::size_t>(std::count(bad.begin(), bad.end(), 1));
  if (static_cast<double>(a.outliers.rows) > oo.max_fraction * static_cast<double>(n))
    return Failure{
        SeriesStatus::too_many_outliers,
        fmt::format("{} of {} rows ({:.2g} %) hold outliers (rate {}, frequency {}, temperature "
                    "{}; running median of {} samples, |deviation| > {:g} MAD-sigma): more than "
                    "{:g} % is not a log with a few glitches",
                    a.outliers.rows, n, 100.0 * static_cast<double>(a.outliers.rows) / static_cast<double>(n),
                    a.outliers.rate, a.outliers.freq, a.outliers.temperature, oo.window, oo.threshold,
                    100 * oo.max_fraction)};
  return std::nullopt;
}

// The method (a.method, a.method_reason): plateaus when the frequency is the
// thermometer, the log holds enough settled plateaus and no rate table; else
// the whole log (ramp).
std::optional<Failure> choose_method(const SeriesInput& in, const SeriesOptions& o, bool table, AxisCalibration& a) {
  a.method = Method::ramp;
  if (a.kind == K::frequency && o.method != Method::ramp && !table) {
    a.plateaus = detect_plateaus({in.time_s, in.chamber_temp_c, in.freq_hz, in.rate}, o.plateau);
    // Only plateaus whose frequency settled count: the old fallback to
    // unsettled holds (soaks shorter than the lag) gives a wrong k, while the
    // whole log through the lag fit does not.
    std::vector<double> settled_temps;
    if (a.plateaus.ok())
      for (const auto& p : a.plateaus.holds)
        if (p.used && p.settled) settled_temps.push_back(p.chamber_temp_c);
    std::sort(settled_temps.begin(), settled_temps.end());
    std::size_t distinct = 0;
    for (std::size_t i = 0; i < settled_temps.size(); ++i)
      if (i == 0 || settled_temps[i] - settled_temps[i - 1] >= o.plateau.distinct_temp_c) ++distinct;
    if (distinct >= o.min_plateaus_for_auto) {
      a.method = Method::plateaus;
      a.method_reason = fmt::format("{} settled plateaus at distinct temperatures", distinct);
    } else if (o.method == Method::plateaus) {
      return Failure{SeriesStatus::too_few_temperatures,
                     fmt::format("found {} usable (settled) plateaus at distinct temperatures; a bias "
                                 "model from plateaus needs at least {} ({}); use the ramp method for a "
                                 "continuous log",
                                 distinct, o.min_plateaus_for_auto,
                                 a.plateaus.message.empty() ? "soaks too short or too few" : a.plateaus.message)};
    } else {
      a.method_reason = fmt::format("{} settled plateaus (fewer than {}): the whole log, binned in T̂", distinct,
                                    o.min_plateaus_for_auto);
    }
  } else if (o.method == Method::plateaus) {
    return Failure{SeriesStatus::bad_input,
                   table ? "a scale factor needs the rate-table segments of the whole log: use the ramp method"
                         : "plateaus need the frequency as thermometer and a chamber column"};
  } else {
    a.method_reason = o.method == Method::ramp ? "forced" : "the whole log, binned in the thermometer variable";
  }
  return std::nullopt;
}

// The plateau calibration of a log a.plateaus holds.
std::optional<Failure> calibrate_plateaus(const SeriesOptions& o, AxisCalibration& a) {
  a.points = calibration_points(a.plateaus);
  if (!a.plateaus.warning.empty()) a.warnings.push_back(a.plateaus.warning);
  CalibrationOptions co = o.plateau_calibration;
  co.bias_order = o.bias_order;
  co.order_selection = o.order_selection;
  const Calibration cal = calibrate(a.points, co);
  if (!cal.ok())
    return Failure{cal.status == CalibrationStatus::thermometer_failed ? SeriesStatus::thermometer_failed
                                                                        : SeriesStatus::bias_failed,
                   cal.message};
  detail::from_plateaus(cal, a);
  return std::nullopt;
}

// The thermometer variable x of every sample: T̂ from the ramp's thermometer
// fit (frequency), the sensor's temperature, or f − freq_ref_hz (none).
std::optional<Failure> thermometer_variable(const SeriesInput& in, const SeriesOptions& o, AxisCalibration& a,
                                            std::vector<double>& x) {
  const std::size_t n = in.time_s.size();
  x.assign(n, 0.0);
  if (a.kind == K::frequency) {
    const ThermalLagFit lag = fit_thermal_lag(in.time_s, in.chamber_temp_c, in.freq_hz, o.lag);
    if (!lag.ok)
      return Failure{SeriesStatus::thermometer_failed, fmt::format("thermometer from the ramp: {}", lag.message)};
    a.has_lag = true;
    a.lag_tau1_s = lag.tau1_s, a.lag_tau2_s = lag.tau2_s;
    a.lag_parallel = lag.parallel, a.lag_weight = lag.path_weight;
    ThermometerFit& th = a.thermometer;
    th.k_hz_per_c = lag.k_hz_per_c, th.f0_hz = lag.f0_hz;
    th.k_std_error = lag.k_std_error, th.f0_std_error = lag.f0_std_error;
    th.max_residual_hz = lag.max_residual_hz, th.nonlinearity = lag.nonlinearity;
    th.residual_sd_hz = lag.residual_sd_hz, th.r_squared = lag.r_squared;
    for (std::size_t i = 0; i < n; ++i) x[i] = (in.freq_hz[i] - th.f0_hz) / th.k_hz_per_c;
  } else if (a.kind == K::sensor) {
    std::copy(in.sensor_temp_c.begin(), in.sensor_temp_c.end(), x.begin());
  } else {
    const auto [lo, hi] = std::minmax_element(in.freq_hz.begin(), in.freq_hz.end());
    a.freq_ref_hz = 0.5 * (*lo + *hi);
    for (std::size_t i = 0; i < n; ++i) x[i] = in.freq_hz[i] - a.freq_ref_hz;
  }
  for (double v : x)
    if (!std::isfinite(v)) return Failure{SeriesStatus::bad_input, "the thermometer variable is not finite"};
  return std::nullopt;
}

// Samples used: not flagged by the robust rule, away from table steps.
std::vector<char> used_samples(const SeriesInput& in, const std::vector<char>& bad, bool table, double settle_s) {
  const std::size_t n = in.time_s.size();
  std::vector<char> use(n, 1);
  for (std::size_t i = 0; i < n; ++i)
    if (bad[i]) use[i] = 0;
  if (table) {
    double last_change = -HUGE_VAL;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0 && in.ref_rate[i] != in.ref_rate[i - 1]) last_change = in.time_s[i];
      if (in.time_s[i] - last_change < settle_s) use[i] = 0;
    }
  }
  return use;
}

// What the used samples span, and a longest step before a pause.
struct UsedRange {
  std::size_t used = 0;
  double xmin = HUGE_VAL, xmax = -HUGE_VAL, fmin = HUGE_VAL, fmax = -HUGE_VAL;
  double max_step_s = 0;  // a step longer than this is a pause (a burst log): it adds no time to a cell
};

UsedRange used_range(const SeriesInput& in, const std::vector<double>& x, const std::vector<char>& use,
                     std::size_t stride) {
  UsedRange u;
  std::vector<double> steps;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i]) {
      ++u.used;
      u.xmin = std::min(u.xmin, x[i]), u.xmax = std::max(u.xmax, x[i]);
      if (!in.freq_hz.empty()) u.fmin = std::min(u.fmin, in.freq_hz[i]), u.fmax = std::max(u.fmax, in.freq_hz[i]);
      if (i > 0 && i % stride == 0) steps.push_back(in.time_s[i] - in.time_s[i - 1]);
    }
  u.max_step_s = 10.0 * std::max(median(steps), 1e-300);
  return u;
}

// Noise per sample of the output from successive differences (robust, MAD),
// table steps left out.
double noise_per_sample(const SeriesInput& in, const std::vector<char>& use, bool table, std::size_t stride) {
  std::vector<double> d;
  for (std::size_t i = 1; i < in.time_s.size(); i += stride)
    if (use[i] && use[i - 1] && (!table || in.ref_rate[i] == in.ref_rate[i - 1])) d.push_back(in.rate[i] - in.rate[i - 1]);
  const double med = median(d);
  for (double& v : d) v = std::abs(v - med);
  return 1.4826 * median(d) / std::sqrt(2.0);
}

// The effective number of distinct temperatures: the perplexity of the time per bin.
double distinct_temperatures(const std::vector<double>& bin_time) {
  const double total = std::accumulate(bin_time.begin(), bin_time.end(), 0.0);
  double hsum = 0;
  for (double t : bin_time)
    if (t > 0) hsum -= t / total * std::log(t / total);
  return std::exp(hsum);
}

// The structures the cross-validation tries (a.rate_term_criterion says why
// the rate term is not tried).
std::optional<Failure> candidate_structures(const SeriesOptions& o, AxisCalibration& a, int bins_used,
                                            bool few_temperatures, bool table, double duration_s,
                                            detail::Candidates& cand) {
  if (few_temperatures) {
    cand.orders = {1};
  } else if (o.bias_order > 0) {
    cand.orders = {o.bias_order};
  } else {
    for (int m = std::max(0, o.order_selection.min_order); m <= std::min(o.order_selection.max_order, bins_used - 2); ++m)
      cand.orders.push_back(m);
  }
  if (cand.orders.empty() || (!few_temperatures && cand.orders.front() > bins_used - 2)) {
    const int need = cand.orders.empty() ? o.order_selection.min_order : cand.orders.front();
    return Failure{SeriesStatus::bias_failed,
                   fmt::format("a bias of order {} needs at least {} distinct temperatures (bins with data); the "
                               "log has {}: the data cannot support it",
                               need, need + 2, bins_used)};
  }
  if (table) {
    cand.sf_orders.clear();
    if (o.scale_factor_order > 0 || few_temperatures) {
      cand.sf_orders.push_back(few_temperatures ? std::min(std::max(o.scale_factor_order, 1), 1) : o.scale_factor_order);
    } else {
      for (int j = 1; j <= std::max(1, o.max_scale_factor_order); ++j) cand.sf_orders.push_back(j);
    }
  }
  std::vector<double>& taus = cand.taus;
  bool heat = false, cool = false;
  for (const auto& cl : a.cells) heat |= cl.direction > 0, cool |= cl.direction < 0;
  if (o.rate_term != TermChoice::on) taus.push_back(0.0);
  if (few_temperatures && o.rate_term != TermChoice::on) {
    a.rate_term_criterion = "not tried: too few distinct temperatures";
  } else if (o.rate_term == TermChoice::off) {
    a.rate_term_criterion = "off";
  } else if (o.rate_term == TermChoice::automatic && !(heat && cool)) {
    a.rate_term_criterion = "not tried: the log does not both heat and cool";
  } else if (o.filter_tau_s > 0) {
    if (3 * o.filter_tau_s >= duration_s)
      return Failure{SeriesStatus::bad_input,
                     fmt::format("the rate term's estimator (tau = {:g} s) needs 3 tau = {:g} s to start; the log "
                                 "lasts {:g} s: give a shorter --rate-tau or leave the rate term out",
                                 o.filter_tau_s, 3 * o.filter_tau_s, duration_s)};
    taus.push_back(o.filter_tau_s);
  } else {
    for (double t : o.tau_grid_s)
      if (t > 0 && 3 * t <= 0.25 * duration_s) taus.push_back(t);
    if (taus.empty() || (taus.size() == 1 && taus[0] == 0))
      a.rate_term_criterion = "not tried: the log is too short for the estimator's start-up";
  }
  if (taus.empty()) taus.push_back(std::min(o.tau_grid_s.front(), duration_s / 12));  // forced on, short log
  return std::nullopt;
}

// The cells of the final fit: those of the chosen τ; at a few temperatures
// without a rate term the window means.
void final_cells(BinnedLog& log, const detail::StructureChoice& pick, bool few_temperatures,
                 const std::vector<char>& use, AxisCalibration& a) {
  if (pick.tau > 0) {
    const CellSet s = log.build(pick.tau, log.t0() + 3.0 * pick.tau);
    a.cells = log.cells_of(s, log.folds());
  } else if (few_temperatures && log.windows().size() > 2) {
    // At a few temperatures the bins hold one or two cells each: the line
    // is fitted to the window means instead (weighted by their samples),
    // which leaves the degrees of freedom its standard errors need.
    a.cells.clear();
    for (const auto& wd : log.windows()) {
      BinCell cell;
      cell.x = wd.x, cell.rate = wd.y, cell.ref_rate = wd.ref;
      cell.samples = wd.m, cell.bin = log.bin_of(wd.x);
      for (std::size_t i = wd.begin; i < wd.end; ++i)
        if (use[i]) cell.duration_s += log.step_s(i);
      cell.std_error = a.noise_sd / std::sqrt(static_cast<double>(cell.samples));
      a.cells.push_back(cell);
    }
  }
}

// The line itself as the least squares of the used samples (what its author
// fits to a log at a few temperatures); its covariance stays the window
// means' (successive samples are not independent).
void line_through_samples(const SeriesInput& in, const std::vector<double>& x, const std::vector<char>& use,
                          double c, CellFit& fit) {
  long double sx = 0, sy = 0, sxx = 0, sxy = 0, cnt = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i]) {
      const long double u = x[i] - c, v = in.rate[i];
      sx += u, sy += v, sxx += u * u, sxy += u * v, ++cnt;
    }
  const long double du = sxx - sx * sx / cnt;
  if (du > 0) {
    const long double slope = (sxy - sx * sy / cnt) / du;
    fit.coef(1) = static_cast<double>(slope);
    fit.coef(0) = static_cast<double>((sy - slope * sx) / cnt - slope * c);
  }
}

// How the order was chosen, every order's scores at the chosen τ and SF
// order, and the rate term's F-test.
void record_choices(const SeriesOptions& o, const detail::StructureChoice& pick, const CellFit& fit, double c,
                    double h, bool few_temperatures, AxisCalibration& a) {
  const std::size_t ncell = a.cells.size();
  const bool with_r = pick.tau > 0;
  a.bias.order = pick.order;
  a.bias.forced = o.bias_order > 0 || few_temperatures;
  a.bias.criterion = few_temperatures   ? "a straight line: too few distinct temperatures for more"
                     : o.bias_order > 0 ? "forced (--bias-order)"
                                        : fmt::format("cross-validation on {} cells binned in x", ncell);
  for (const auto& sc : a.structure_scores)
    if (sc.tau_s == pick.tau && sc.sf_order == pick.sf) {
      const CellFit f = detail::fit_cells(a.cells, sc.order, with_r, pick.sf, c, h, few_temperatures);
      a.bias.scores.push_back({sc.order, sc.cv_rms, f.ok ? std::sqrt(f.rss / static_cast<double>(ncell - f.params)) : NAN,
                               NAN});
    }
  if (with_r) {
    const CellFit without = detail::fit_cells(a.cells, a.bias.order, false, pick.sf, c, h, few_temperatures);
    a.rate_p_value = without.ok ? detail::f_test_p(without, fit, ncell) : 0.0;
    a.rate_term_criterion = fmt::format("{}; tau chosen {}; F-test p = {:.3g}",
                                        o.rate_term == TermChoice::on ? "forced" : "kept by cross-validation",
                                        o.filter_tau_s > 0 ? "by --rate-tau" : "by cross-validation", a.rate_p_value);
  } else if (a.rate_term_criterion.empty()) {
    a.rate_term_criterion = "left out by cross-validation";
  }
  a.rate_term = with_r;
}

// The fit's coefficients, standard errors and covariance into `a`; the cells'
// residuals and the figures from them.
void unpack_fit(const CellFit& fit, int sf_order, AxisCalibration& a) {
  const bool with_r = a.rate_term;
  const int m = a.bias.order;
  a.bias.coefficients.assign(fit.coef.data(), fit.coef.data() + m + 1);
  a.bias.std_errors.clear();
  a.bias_covariance.assign(m + 1, std::vector<double>(m + 1));
  for (int i = 0; i <= m; ++i) {
    a.bias.std_errors.push_back(std::sqrt(fit.cov(i, i)));
    for (int j = 0; j <= m; ++j) a.bias_covariance[i][j] = fit.cov(i, j);
  }
  int col = m + 1;
  if (with_r) {
    a.rate_coefficient = fit.coef(col), a.rate_std_error = std::sqrt(fit.cov(col, col));
    ++col;
  }
  if (sf_order >= 0)
    for (int j = 0; j <= sf_order; ++j, ++col) {
      a.scale_factor_ppm.push_back(fit.coef(col));
      a.scale_factor_std_error_ppm.push_back(std::sqrt(fit.cov(col, col)));
    }
  const std::size_t ncell = a.cells.size();
  double ss = 0, chi = 0, tss = 0, ymean = 0;
  for (std::size_t i = 0; i < ncell; ++i) ymean += a.cells[i].rate - a.cells[i].ref_rate;
  ymean /= static_cast<double>(ncell);
  for (std::size_t i = 0; i < ncell; ++i) {
    BinCell& cl = a.cells[i];
    cl.residual = cl.rate - detail::predict_cell(fit, m, with_r, sf_order, cl.x, cl.temp_rate, cl.ref_rate);
    a.bias.temp_hat_c.push_back(cl.x);
    a.bias.residuals.push_back(cl.residual);
    a.bias.max_residual = std::max(a.bias.max_residual, std::abs(cl.residual));
    ss += cl.residual * cl.residual;
    tss += (cl.rate - cl.ref_rate - ymean) * (cl.rate - cl.ref_rate - ymean);
    if (cl.std_error > 0) chi += (cl.residual / cl.std_error) * (cl.residual / cl.std_error);
  }
  a.bias.residual_sd = std::sqrt(ss / static_cast<double>(ncell - fit.params));
  a.bias.r_squared = tss > 0 ? 1.0 - ss / tss : NAN;
  a.drift = std::sqrt(chi / static_cast<double>(ncell));
  a.heating = summarise(a.cells, 1), a.cooling = summarise(a.cells, -1), a.steady = summarise(a.cells, 0);
}

// The same windows as the cross-validation, predicted by the final fit.
void in_sample_residual(BinnedLog& log, const CellFit& fit, int sf_order, AxisCalibration& a) {
  if (log.windows().empty()) return;
  const bool with_r = a.rate_term;
  if (with_r) log.estimate_rate(a.filter_tau_s);
  double se = 0;
  for (const auto& wd : log.windows()) {
    const double rw = with_r ? log.mean_rate(wd) : 0.0;
    const double e = wd.y - detail::predict_cell(fit, a.bias.order, with_r, sf_order, wd.x, rw, wd.ref);
    se += e * e;
  }
  a.in_sample_residual = std::sqrt(se / static_cast<double>(log.windows().size()));
}

// Prediction band over the range: q(x) and SF(x) with their 1σ from the covariance.
void prediction_band(const CellFit& fit, int sf_order, std::size_t points, double xmin, double xmax,
                     AxisCalibration& a) {
  const int m = a.bias.order;
  const std::size_t bp = std::max<std::size_t>(points, 2);
  for (std::size_t k = 0; k < bp; ++k) {
    BandPoint b;
    b.x = xmin + (xmax - xmin) * static_cast<double>(k) / static_cast<double>(bp - 1);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(fit.params);
    double p = 1;
    for (int i = 0; i <= m; ++i, p *= b.x) v(i) = p;
    b.q = fit::evaluate_polynomial(a.bias.coefficients, b.x);
    b.q_sigma = std::sqrt(std::max(0.0, double(v.transpose() * fit.cov * v)));
    if (sf_order >= 0) {
      Eigen::VectorXd s = Eigen::VectorXd::Zero(fit.params);
      const int s0 = m + 1 + (a.rate_term ? 1 : 0);
      p = 1;
      for (int j = 0; j <= sf_order; ++j, p *= b.x) s(s0 + j) = p;
      b.sf_ppm = fit::evaluate_polynomial(a.scale_factor_ppm, b.x);
      b.sf_sigma_ppm = std::sqrt(std::max(0.0, double(s.transpose() * fit.cov * s)));
    }
    a.band.push_back(b);
  }
}

// Which structural choice failed, from the scores and the cells, when the
// fit leaves drift far above the noise.
std::string drift_cause(const SeriesOptions& o, const detail::Candidates& cand, int sf_order, bool few_temperatures,
                        const AxisCalibration& a) {
  const bool with_r = a.rate_term;
  const int m = a.bias.order;
  const double hc = a.heating.mean - a.cooling.mean;
  const double hc_se = std::sqrt(a.heating.sd * a.heating.sd / static_cast<double>(std::max<std::size_t>(a.heating.cells, 1)) +
                                 a.cooling.sd * a.cooling.sd / static_cast<double>(std::max<std::size_t>(a.cooling.cells, 1)));
  const int top_order = cand.orders.back(), top_sf = cand.sf_orders.back();
  if (few_temperatures)
    return fmt::format(
        "order: a log at about {:.1f} distinct temperatures supports a line only; record a "
        "ramp or more plateaus",
        a.distinct_temperatures);
  if (a.heating.cells > 1 && a.cooling.cells > 1 && std::abs(hc) > 3 * hc_se && std::abs(hc) > 3 * a.steady.sd)
    return with_r ? fmt::format(
                        "lag: heating and cooling cells still differ by {:.3g} with the rate term (tau "
                        "= {:g} s): the bias lags the thermometer otherwise; try --rate-tau",
                        hc, a.filter_tau_s)
                  : fmt::format(
                        "rate term: heating and cooling cells differ by {:.3g} (hysteresis): try "
                        "--rate-term on",
                        hc);
  if (sf_order >= 0 && sf_order == top_sf && o.scale_factor_order == 0)
    return fmt::format("SF: the scale factor took the highest order tried ({}): try --sf-order with more", sf_order);
  if (m == top_order)
    return o.bias_order > 0 ? fmt::format("order: the bias order {} is forced: try --bias-order auto", m)
                            : fmt::format(
                                  "order: the bias took the highest order tried ({}): try "
                                  "--bias-order {}",
                                  m, std::min(7, m + 1));
  return "order, rate term and SF all chose below their limits: the log holds an effect outside the model family";
}

}  // namespace

// 1. the input and its glitches; 2. the method (plateaus end here); 3. the
// thermometer variable x and the samples used; 4. the cells binned in x;
// 5. the structure by cross-validation; 6. the final fit and its figures.
AxisCalibration calibrate_series(const SeriesInput& raw, const SeriesOptions& o) {
  AxisCalibration a;
  SeriesInput in = raw;
  a.kind = o.thermometer;
  if (auto f = check_input(in, a.kind)) return failed(a, *f);
  const std::size_t n = in.time_s.size();
  const bool table = !in.ref_rate.empty();
  std::vector<char> bad;
  std::vector<std::vector<double>> repaired;
  if (auto f = repair_glitches(in, o.outliers, a, bad, repaired)) return failed(a, *f);

  if (auto f = choose_method(in, o, table, a)) return failed(a, *f);
  if (a.method == Method::plateaus) {
    if (auto f = calibrate_plateaus(o, a)) return failed(a, *f);
    return a;
  }

  std::vector<double> x;
  if (auto f = thermometer_variable(in, o, a, x)) return failed(a, *f);
  const std::vector<char> use = used_samples(in, bad, table, o.table_settle_s);
  // Robust statistics from at most ~10⁶ samples (a stride through long logs).
  const std::size_t stride = std::max<std::size_t>(1, n / 1'000'000);
  const UsedRange range = used_range(in, x, use, stride);
  const double xmin = range.xmin, xmax = range.xmax;
  if (range.used < 10 || !(xmax > xmin))
    return failed(a, SeriesStatus::too_few_temperatures, "the thermometer variable does not change over the log");
  a.x_min = xmin, a.x_max = xmax;
  if (a.kind == K::frequency) a.temp_hat_min_c = xmin, a.temp_hat_max_c = xmax;
  if (!in.freq_hz.empty()) a.freq_min_hz = range.fmin, a.freq_max_hz = range.fmax;
  a.noise_sd = noise_per_sample(in, use, table, stride);

  BinnedLog log(in, x, use, table, o, xmin, xmax, range.max_step_s, a.noise_sd);
  if (const std::string why = log.find_levels(); !why.empty()) return failed(a, SeriesStatus::bad_input, why);
  // Without a rate term nothing is dropped: the estimator's start-up matters
  // only to a fit that uses its output.
  const CellSet plain = log.build(0.0, log.t0());
  a.cells = log.cells_of(plain, log.folds());
  a.distinct_temperatures = distinct_temperatures(plain.bin_time);
  const int bins_used = log.bins_in(a.cells);
  const char* xunit = a.kind == K::none ? "Hz" : "°C";
  // A log at a few temperatures (two holds) supports a straight line, as
  // its author would fit one, and no more.
  const bool few_temperatures = a.distinct_temperatures < o.min_distinct_temperatures;
  if (bins_used < 2 || a.distinct_temperatures < 1.5)
    return failed(a, SeriesStatus::too_few_temperatures,
                  fmt::format("too few distinct temperatures: the log spends its time at about {:.1f} distinct "
                              "values of the thermometer ({:.3g}..{:.3g} {} in {} bins, {} with data); a model "
                              "needs at least two: record a ramp or more plateaus",
                              a.distinct_temperatures, xmin, xmax, xunit, log.bins(), bins_used));
  if (few_temperatures && o.bias_order > 1)
    return failed(a, SeriesStatus::bias_failed,
                  fmt::format("a bias of order {} needs more than the about {:.1f} distinct temperatures the log "
                              "holds ({:.3g}..{:.3g} {}): the data cannot support it; record a ramp or more "
                              "plateaus",
                              o.bias_order, a.distinct_temperatures, xmin, xmax, xunit));

  // The held-out windows come after the longest start-up tried, so that
  // every structure is scored on the same windows.
  const double c = 0.5 * (xmin + xmax), h = 0.5 * (xmax - xmin);
  detail::Candidates cand;
  if (auto f = candidate_structures(o, a, bins_used, few_temperatures, table, log.duration_s(), cand))
    return failed(a, *f);
  log.make_windows(log.t0() + 3.0 * *std::max_element(cand.taus.begin(), cand.taus.end()));
  const detail::StructureChoice pick =
      detail::select_structure(log, plain, cand, c, h, few_temperatures, o, a.structure_scores);
  a.cv_residual = pick.scored ? pick.score : NAN;
  a.selection = pick.scored ? fmt::format(
                                  "blocked cross-validation over time ({} blocks, {:g} s means; the "
                                  "simplest one the best does not beat by 1 SE of the blocks' gain)",
                                  log.folds(), o.cv_window_s)
                            : "too few data to cross-validate: the simplest structure";
  const bool with_r = pick.tau > 0;
  const int sf_order = pick.sf;
  a.filter_tau_s = with_r ? pick.tau : 0.0;

  final_cells(log, pick, few_temperatures, use, a);
  CellFit fit = detail::fit_cells(a.cells, pick.order, with_r, sf_order, c, h, few_temperatures);
  if (!fit.ok) return failed(a, SeriesStatus::bias_failed, fit.why);
  if (few_temperatures && !with_r && sf_order < 0 && pick.order == 1) line_through_samples(in, x, use, c, fit);
  record_choices(o, pick, fit, c, h, few_temperatures, a);
  if (few_temperatures)
    a.warnings.push_back(fmt::format(
        "the log holds about {:.1f} distinct temperatures ({:.3g}..{:.3g} {}): a straight line (order 1), which cannot "
        "show curvature; record a ramp or more plateaus for more",
        a.distinct_temperatures, xmin, xmax, xunit));
  unpack_fit(fit, sf_order, a);
  in_sample_residual(log, fit, sf_order, a);
  prediction_band(fit, sf_order, o.band_points, xmin, xmax, a);
  if (a.drift > o.drift_ratio) {
    const std::string msg = fmt::format(
        "the fit leaves drift far above the noise: cell residuals are {:.1f}× their standard errors (rms; max "
        "|residual| "
        "{:.3g} against noise {:.3g} per sample): the model family does not fit this log; {}",
        a.drift, a.bias.max_residual, a.noise_sd, drift_cause(o, cand, sf_order, few_temperatures, a));
    if (o.strict) return failed(a, SeriesStatus::drift, msg);
    a.warnings.push_back(msg);
  }
  return a;
}

std::vector<AxisCalibration> calibrate_axes(std::span<const SeriesInput> axes, const SeriesOptions& options) {
  std::vector<AxisCalibration> out;
  out.reserve(axes.size());
  for (const auto& ax : axes) out.push_back(calibrate_series(ax, options));
  return out;
}

double bias_sigma(const AxisCalibration& c, double x) noexcept {
  const std::size_t p = c.bias_covariance.size();
  double var = 0;
  double xi = 1;
  for (std::size_t i = 0; i < p; ++i, xi *= x) {
    double xj = 1;
    for (std::size_t j = 0; j < p; ++j, xj *= x) var += xi * xj * c.bias_covariance[i][j];
  }
  return std::sqrt(std::max(0.0, var));
}

core::CompensationModel<double> compensation_model(const AxisCalibration& c) {
  core::CompensationModel<double> m;
  m.thermometer.kind = c.kind;
  m.thermometer.k_hz_per_c = c.thermometer.k_hz_per_c;
  m.thermometer.f0_hz = c.thermometer.f0_hz;
  m.thermometer.freq_ref_hz = c.freq_ref_hz;
  m.bias.count = std::min(c.bias.coefficients.size(), m.bias.capacity);
  for (std::size_t i = 0; i < m.bias.count; ++i) m.bias.coefficients[i] = c.bias.coefficients[i];
  m.freq_min_hz = c.freq_min_hz, m.freq_max_hz = c.freq_max_hz;
  m.x_min = c.x_min, m.x_max = c.x_max;
  if (c.rate_term) m.rate_term = {c.rate_coefficient, c.filter_tau_s};
  m.scale_factor.count = std::min(c.scale_factor_ppm.size(), m.scale_factor.capacity);
  for (std::size_t i = 0; i < m.scale_factor.count; ++i) m.scale_factor.coefficients_ppm[i] = c.scale_factor_ppm[i];
  return m;
}

std::size_t compensate_series(const core::CompensationModel<double>& model, std::span<const double> t,
                              std::span<const double> f, std::span<const double> sensor, std::span<const double> rate,
                              std::span<double> out, core::OutOfRangePolicy policy) {
  core::Compensator<double> comp(model, policy);
  for (std::size_t i = 0; i < rate.size(); ++i) {
    const double dt = i == 0 ? 0.0 : t[i] - t[i - 1];
    out[i] = comp.apply(f.empty() ? 0.0 : f[i], sensor.empty() ? 0.0 : sensor[i], rate[i], dt).rate;
  }
  return static_cast<std::size_t>(comp.out_of_range());
}

}  // namespace resotherm::calib
