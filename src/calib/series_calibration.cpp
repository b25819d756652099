#include "resotherm/calib/series_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "format_text.hpp"
#include "resotherm/fit/f_distribution.hpp"
#include "resotherm/fit/least_squares.hpp"
#include "resotherm/fit/order_selection.hpp"

namespace resotherm::calib {

namespace {

AxisCalibration failed(AxisCalibration c, SeriesStatus s, std::string why) {
  c.status = s;
  c.message = std::move(why);
  return c;
}

double binomial(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// T[i][j]: coefficient of xⁱ in ((x − c)/h)ʲ, i ≤ j ≤ m.
Eigen::MatrixXd power_map(int m, double c, double h) {
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(m + 1, m + 1);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= j; ++i) t(i, j) = binomial(j, i) * std::pow(-c, j - i) / std::pow(h, j);
  return t;
}

struct CellFit {
  bool ok = false;
  std::string why;
  Eigen::VectorXd coef;  // plain: c0..cm, [d], [s0..s_sf] (ppm)
  Eigen::MatrixXd cov;
  Eigen::VectorXd residuals;
  double rss = 0;
  int params = 0;
};

// Ordinary least squares on the cells: y = Σ aⱼ uʲ [+ d r] [+ 1e-6 Ω Σ bⱼ uʲ],
// u = (x − c)/h; columns scaled to unit max, pivoted Householder QR.
// weighted: each cell's row scaled by √samples (a log at a few temperatures:
// the line through the clusters' means, as a fit to the samples gives).
CellFit fit_cells(const std::vector<BinCell>& cells, int order, bool use_r, int sf_order, double c, double h,
                  bool weighted = false) {
  CellFit f;
  const auto n = static_cast<Eigen::Index>(cells.size());
  const int p = order + 1 + (use_r ? 1 : 0) + (sf_order >= 0 ? sf_order + 1 : 0);
  f.params = p;
  if (n <= p) {
    f.why = detail::format_text("%d coefficients need more than %d cells", p, static_cast<int>(n));
    return f;
  }
  Eigen::MatrixXd a(n, p);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const BinCell& cl = cells[static_cast<std::size_t>(i)];
    const double u = (cl.x - c) / h;
    int col = 0;
    double up = 1;
    for (int j = 0; j <= order; ++j, up *= u) a(i, col++) = up;
    if (use_r) a(i, col++) = cl.temp_rate;
    up = 1;
    if (sf_order >= 0)
      for (int j = 0; j <= sf_order; ++j, up *= u) a(i, col++) = 1e-6 * cl.ref_rate * up;
    y(i) = cl.rate - cl.ref_rate;
    if (weighted) {
      const double wt = std::sqrt(static_cast<double>(cl.samples));
      a.row(i) *= wt, y(i) *= wt;
    }
  }
  Eigen::VectorXd scale(p);
  for (int j = 0; j < p; ++j) {
    scale(j) = a.col(j).cwiseAbs().maxCoeff();
    if (!(scale(j) > 0)) {
      f.why = "a regressor is zero in every cell";
      return f;
    }
    a.col(j) /= scale(j);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-12);
  if (qr.rank() < p) {
    f.why = "the cells do not determine every coefficient (rank deficient)";
    return f;
  }
  const Eigen::VectorXd b = qr.solve(y);
  f.residuals = y - a * b;
  f.rss = f.residuals.squaredNorm();
  const double s2 = f.rss / static_cast<double>(n - p);
  // (AᵀA)⁻¹ = P R⁻¹ R⁻ᵀ Pᵀ.
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd rinv = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd perm = qr.colsPermutation();
  Eigen::MatrixXd cov = perm * (rinv * rinv.transpose()) * perm.transpose() * s2;
  // Undo the column scaling, then map the u-powers to plain powers.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(p, p);
  m.topLeftCorner(order + 1, order + 1) = power_map(order, c, h);
  int col = order + 1;
  if (use_r) m(col, col) = 1, ++col;
  if (sf_order >= 0) m.block(col, col, sf_order + 1, sf_order + 1) = power_map(sf_order, c, h);
  const Eigen::VectorXd unscaled = b.cwiseQuotient(scale);
  const Eigen::MatrixXd inv_s = scale.cwiseInverse().asDiagonal();
  f.coef = m * unscaled;
  f.cov = m * inv_s * cov * inv_s * m.transpose();
  f.ok = true;
  return f;
}

double f_test_p(const CellFit& lo, const CellFit& hi, std::size_t n) {
  const double d1 = hi.params - lo.params, d2 = static_cast<double>(n) - hi.params;
  if (d1 <= 0 || d2 <= 0 || !(hi.rss > 0)) return hi.rss < lo.rss ? 0.0 : 1.0;
  return fit::f_upper_tail(((lo.rss - hi.rss) / d1) / (hi.rss / d2), d1, d2);
}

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

// The plateau calibration into an AxisCalibration.
void from_plateaus(const Calibration& cal, AxisCalibration& a) {
  a.thermometer = cal.thermometer;
  a.bias = cal.bias;
  const std::size_t p = cal.bias.std_errors.size();
  std::vector<std::vector<double>> cov(p, std::vector<double>(p, 0.0));
  for (std::size_t i = 0; i < p; ++i) cov[i][i] = cal.bias.std_errors[i] * cal.bias.std_errors[i];
  a.bias_covariance = std::move(cov);
  a.freq_min_hz = cal.freq_min_hz, a.freq_max_hz = cal.freq_max_hz;
  a.temp_hat_min_c = a.x_min = cal.temp_hat_min_c;
  a.temp_hat_max_c = a.x_max = cal.temp_hat_max_c;
}

}  // namespace

std::vector<double> causal_temperature_rate(std::span<const double> t, std::span<const double> x, double tau_s) {
  std::vector<double> r(x.size());
  core::TemperatureRateEstimator<double> est;
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = est.update(x[i], i == 0 ? 0.0 : t[i] - t[i - 1], tau_s);
  return r;
}

AxisCalibration calibrate_series(const SeriesInput& raw, const SeriesOptions& o) {
  AxisCalibration a;
  SeriesInput in = raw;
  a.kind = o.thermometer;
  const std::size_t n = in.time_s.size();
  using K = core::ThermometerKind;
  auto sized = [&](std::span<const double> s) { return s.empty() || s.size() == n; };
  if (n < 10 || in.rate.size() != n || !sized(in.chamber_temp_c) || !sized(in.sensor_temp_c) ||
      !sized(in.freq_hz) || !sized(in.ref_rate))
    return failed(a, SeriesStatus::bad_input, "the log needs time and rate columns of equal length (at least 10 rows)");
  if (a.kind == K::sensor && in.sensor_temp_c.empty())
    return failed(a, SeriesStatus::bad_input, "a sensor thermometer needs a temperature column");
  if (a.kind != K::sensor && in.freq_hz.empty())
    return failed(a, SeriesStatus::bad_input, "this thermometer needs a frequency column");
  if (a.kind == K::frequency && in.chamber_temp_c.empty())
    return failed(a, SeriesStatus::bad_input,
                  "the frequency as thermometer needs a reference temperature column (or use a sensor thermometer, "
                  "or no reference)");
  const bool table = !in.ref_rate.empty();

  // Glitched samples (outlier_rejection.hpp) in every column the fit reads:
  // left out of the cells; in the thermometer's columns replaced by the
  // interpolation of their neighbours, so the lag fit, the plateaus and the
  // rate estimator do not see them.
  std::vector<char> bad(n, 0);
  std::vector<std::vector<double>> repaired;
  repaired.reserve(3);
  auto scan = [&](std::span<const double>& col, std::size_t& count, bool repair, std::span<const double> minus = {}) {
    if (col.empty()) return;
    OutlierScan s;
    if (minus.empty()) {
      s = scan_outliers(col, o.outliers, in.time_s);
    } else {
      std::vector<double> d(n);
      for (std::size_t i = 0; i < n; ++i) d[i] = col[i] - minus[i];
      s = scan_outliers(d, o.outliers, in.time_s);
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
  if (static_cast<double>(a.outliers.rows) > o.outliers.max_fraction * static_cast<double>(n))
    return failed(a, SeriesStatus::too_many_outliers,
                  detail::format_text("%zu of %zu rows (%.2g %%) hold outliers (rate %zu, frequency %zu, temperature "
                                      "%zu; running median of %zu samples, |deviation| > %g MAD-sigma): more than "
                                      "%g %% is not a log with a few glitches",
                                      a.outliers.rows, n, 100.0 * static_cast<double>(a.outliers.rows) / static_cast<double>(n),
                                      a.outliers.rate, a.outliers.freq, a.outliers.temperature, o.outliers.window,
                                      o.outliers.threshold, 100 * o.outliers.max_fraction));

  // 2. The method.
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
      a.method_reason = detail::format_text("%zu settled plateaus at distinct temperatures", distinct);
    } else if (o.method == Method::plateaus) {
      return failed(a, SeriesStatus::too_few_temperatures,
                    detail::format_text("found %zu usable (settled) plateaus at distinct temperatures; a bias "
                                        "model from plateaus needs at least %zu (%s); use the ramp method for a "
                                        "continuous log",
                                        distinct, o.min_plateaus_for_auto,
                                        a.plateaus.message.empty() ? "soaks too short or too few" : a.plateaus.message.c_str()));
    } else {
      a.method_reason = detail::format_text("%zu settled plateaus (fewer than %zu): the whole log, binned in T̂", distinct,
                                            o.min_plateaus_for_auto);
    }
  } else if (o.method == Method::plateaus) {
    return failed(a, SeriesStatus::bad_input,
                  table ? "a scale factor needs the rate-table segments of the whole log: use the ramp method"
                        : "plateaus need the frequency as thermometer and a chamber column");
  } else {
    a.method_reason = o.method == Method::ramp ? "forced" : "the whole log, binned in the thermometer variable";
  }
  if (a.method == Method::plateaus) {
    a.points = calibration_points(a.plateaus);
    if (!a.plateaus.warning.empty()) a.warnings.push_back(a.plateaus.warning);
    CalibrationOptions co = o.plateau_calibration;
    co.bias_order = o.bias_order;
    co.order_selection = o.order_selection;
    const Calibration cal = calibrate(a.points, co);
    if (!cal.ok())
      return failed(a, cal.status == CalibrationStatus::thermometer_failed ? SeriesStatus::thermometer_failed
                                                                            : SeriesStatus::bias_failed,
                    cal.message);
    from_plateaus(cal, a);
    return a;
  }

  // 1. The thermometer variable.
  std::vector<double> x(n);
  if (a.kind == K::frequency) {
    const ThermalLagFit lag = fit_thermal_lag(in.time_s, in.chamber_temp_c, in.freq_hz, o.lag);
    if (!lag.ok) return failed(a, SeriesStatus::thermometer_failed, "thermometer from the ramp: " + lag.message);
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
    if (!std::isfinite(v)) return failed(a, SeriesStatus::bad_input, "the thermometer variable is not finite");
  // Samples used: not flagged by the robust rule, away from table steps.
  std::vector<char> use(n, 1);
  for (std::size_t i = 0; i < n; ++i)
    if (bad[i]) use[i] = 0;
  if (table) {
    double last_change = -HUGE_VAL;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0 && in.ref_rate[i] != in.ref_rate[i - 1]) last_change = in.time_s[i];
      if (in.time_s[i] - last_change < o.table_settle_s) use[i] = 0;
    }
  }
  const double t0 = in.time_s[0], duration_s = in.time_s[n - 1] - t0;
  // Robust statistics from at most ~10⁶ samples (a stride through long logs).
  const std::size_t stride = std::max<std::size_t>(1, n / 1'000'000);
  double xmin = HUGE_VAL, xmax = -HUGE_VAL, fmin = HUGE_VAL, fmax = -HUGE_VAL;
  std::size_t used = 0;
  std::vector<double> steps;
  for (std::size_t i = 0; i < n; ++i)
    if (use[i]) {
      ++used;
      xmin = std::min(xmin, x[i]), xmax = std::max(xmax, x[i]);
      if (!in.freq_hz.empty()) fmin = std::min(fmin, in.freq_hz[i]), fmax = std::max(fmax, in.freq_hz[i]);
      if (i > 0 && i % stride == 0) steps.push_back(in.time_s[i] - in.time_s[i - 1]);
    }
  if (used < 10 || !(xmax > xmin))
    return failed(a, SeriesStatus::too_few_temperatures, "the thermometer variable does not change over the log");
  a.x_min = xmin, a.x_max = xmax;
  if (a.kind == K::frequency) a.temp_hat_min_c = xmin, a.temp_hat_max_c = xmax;
  if (!in.freq_hz.empty()) a.freq_min_hz = fmin, a.freq_max_hz = fmax;
  // A step longer than this is a pause (a burst log): it adds no time to a cell.
  const double max_step_s = 10.0 * std::max(median(steps), 1e-300);

  // Noise per sample of the output from successive differences (robust, MAD),
  // table steps left out.
  {
    std::vector<double> d;
    for (std::size_t i = 1; i < n; i += stride)
      if (use[i] && use[i - 1] && (!table || in.ref_rate[i] == in.ref_rate[i - 1])) d.push_back(in.rate[i] - in.rate[i - 1]);
    const double med = median(d);
    for (double& v : d) v = std::abs(v - med);
    a.noise_sd = 1.4826 * median(d) / std::sqrt(2.0);
  }

  // 3. Cells: a flat accumulator indexed by (fold, bin, direction, table level).
  const std::size_t nb = std::max<std::size_t>(o.bins, 2);
  const double w = (xmax - xmin) / static_cast<double>(nb);
  std::vector<double> levels{0.0};
  if (table) {
    levels.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (use[i] && (levels.empty() || in.ref_rate[i] != levels.back())) {
        if (std::find(levels.begin(), levels.end(), in.ref_rate[i]) == levels.end()) levels.push_back(in.ref_rate[i]);
        if (levels.size() > 64)
          return failed(a, SeriesStatus::bad_input,
                        "the reference rate takes more than 64 values: a rate table holds segments of constant rate");
      }
    if (levels.size() < 2) return failed(a, SeriesStatus::bad_input, "the reference rate never changes: no scale factor");
  }
  const std::size_t nl = levels.size();
  const std::size_t folds = std::max<std::size_t>(o.cv_folds, 2);
  auto fold_of = [&](double t) {
    return std::min(folds - 1, static_cast<std::size_t>((t - t0) / duration_s * static_cast<double>(folds)));
  };
  std::vector<std::uint8_t> level_of(n, 0);  // ≤ 64 levels
  if (table)
    for (std::size_t i = 0; i < n; ++i)
      level_of[i] = static_cast<std::uint8_t>(std::find(levels.begin(), levels.end(), in.ref_rate[i]) - levels.begin());
  auto bin_of = [&](double xi) { return std::min(nb - 1, static_cast<std::size_t>(std::max(0.0, (xi - xmin) / w))); };
  auto step_s = [&](std::size_t i) {
    const double dt = i + 1 < n ? in.time_s[i + 1] - in.time_s[i] : in.time_s[i] - in.time_s[i - 1];
    return std::min(dt, max_step_s);
  };
  // A cell needs min_cell_s of data, or less on a log with little data (a
  // burst log: 20 s bursts, minutes apart): 1/(2·bins) of the data time.
  double data_s = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (use[i]) data_s += step_s(i);
  const double min_cell_s = std::min(o.min_cell_s, data_s / (2.0 * static_cast<double>(nb)));
  struct Acc { double x = 0, y = 0, r = 0, dur = 0; std::size_t m = 0; };
  struct CellSet {
    std::vector<Acc> acc;  // folds × nb × 3 × nl
    std::vector<double> bin_time;
  };
  // The causal estimator's r for τ (0: the direction only, from the default
  // τ), its direction threshold, and the cells of the samples after t_start.
  const double direction_tau_s = o.filter_tau_s > 0 ? o.filter_tau_s : 120.0;
  std::vector<std::uint32_t> cell_base;
  struct Window { std::size_t begin = 0, end = 0, fold = 0; double x = 0, y = 0, ref = 0, r = 0; std::size_t m = 0; };
  std::vector<Window> windows;
  std::vector<std::int32_t> win_of;  // the window of each sample (−1: none), once the windows are made
  std::vector<double> wsum;          // Σ r over each window, from the last build with τ > 0
  std::vector<double> r(n);
  auto rate_of = [&](double tau_s) {  // into r, no new allocation
    core::TemperatureRateEstimator<double> est;
    for (std::size_t i = 0; i < n; ++i) r[i] = est.update(x[i], i == 0 ? 0.0 : in.time_s[i] - in.time_s[i - 1], tau_s);
  };
  auto build = [&](double tau_s, double t_start) {
    rate_of(tau_s > 0 ? tau_s : direction_tau_s);
    std::vector<double> absr;
    for (std::size_t i = 0; i < n; i += stride)
      if (use[i] && in.time_s[i] >= t_start) absr.push_back(std::abs(r[i]));
    double r_thr = 0;
    if (!absr.empty()) {
      const auto k = static_cast<std::ptrdiff_t>(absr.size() * 95 / 100);
      std::nth_element(absr.begin(), absr.begin() + k, absr.end());
      r_thr = o.direction_threshold * absr[static_cast<std::size_t>(k)];
    }
    CellSet s;
    s.acc.assign(folds * nb * 3 * nl, Acc{});
    s.bin_time.assign(nb, 0.0);
    if (cell_base.empty()) {  // (fold, bin) of each sample: the same for every τ
      cell_base.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        cell_base[i] = static_cast<std::uint32_t>((fold_of(in.time_s[i]) * nb + bin_of(x[i])) * 3);
    }
    const bool windowed = tau_s > 0 && !win_of.empty();
    if (windowed) wsum.assign(windows.size(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!use[i] || in.time_s[i] < t_start) continue;
      const std::size_t dir = r[i] > r_thr ? 2 : (r[i] < -r_thr ? 0 : 1);
      Acc& c = s.acc[(cell_base[i] + dir) * nl + level_of[i]];
      const double dt = step_s(i);
      c.x += x[i], c.y += in.rate[i], c.r += tau_s > 0 ? r[i] : 0.0, c.dur += dt, ++c.m;
      s.bin_time[(cell_base[i] / 3) % nb] += dt;
      if (windowed && win_of[i] >= 0) wsum[static_cast<std::size_t>(win_of[i])] += r[i];
    }
    return s;
  };
  // The cells of every fold but `left_out` (folds: all).
  auto cells_of = [&](const CellSet& s, std::size_t left_out) {
    std::vector<BinCell> cells;
    const std::size_t per_fold = nb * 3 * nl;
    for (std::size_t k = 0; k < per_fold; ++k) {
      Acc c;
      for (std::size_t f = 0; f < folds; ++f) {
        if (f == left_out) continue;
        const Acc& q = s.acc[f * per_fold + k];
        c.x += q.x, c.y += q.y, c.r += q.r, c.dur += q.dur, c.m += q.m;
      }
      if (c.m == 0 || c.dur < min_cell_s) continue;
      BinCell cell;
      cell.bin = k / (3 * nl);
      cell.direction = static_cast<int>((k / nl) % 3) - 1;
      const double cm = static_cast<double>(c.m);
      cell.x = c.x / cm, cell.rate = c.y / cm, cell.temp_rate = c.r / cm, cell.ref_rate = levels[k % nl];
      cell.duration_s = c.dur, cell.samples = c.m;
      cell.std_error = a.noise_sd / std::sqrt(cm);
      cells.push_back(cell);
    }
    return cells;
  };
  auto bins_in = [&](const std::vector<BinCell>& cells) {
    std::vector<char> seen(nb, 0);
    for (const auto& cl : cells) seen[cl.bin] = 1;
    return static_cast<int>(std::count(seen.begin(), seen.end(), 1));
  };

  // Without a rate term nothing is dropped: the estimator's start-up matters
  // only to a fit that uses its output.
  const CellSet plain = build(0.0, t0);
  a.cells = cells_of(plain, folds);
  {
    const double total = std::accumulate(plain.bin_time.begin(), plain.bin_time.end(), 0.0);
    double hsum = 0;
    for (double t : plain.bin_time)
      if (t > 0) hsum -= t / total * std::log(t / total);
    a.distinct_temperatures = std::exp(hsum);
  }
  const int bins_used = bins_in(a.cells);
  const char* xunit = a.kind == K::none ? "Hz" : "°C";
  // A log at a few temperatures (two holds) supports a straight line, as
  // its author would fit one, and no more.
  const bool few_temperatures = a.distinct_temperatures < o.min_distinct_temperatures;
  if (bins_used < 2 || a.distinct_temperatures < 1.5)
    return failed(a, SeriesStatus::too_few_temperatures,
                  detail::format_text("too few distinct temperatures: the log spends its time at about %.1f distinct "
                                      "values of the thermometer (%.3g..%.3g %s in %zu bins, %d with data); a model "
                                      "needs at least two: record a ramp or more plateaus",
                                      a.distinct_temperatures, xmin, xmax, xunit, nb, bins_used));
  if (few_temperatures && o.bias_order > 1)
    return failed(a, SeriesStatus::bias_failed,
                  detail::format_text("a bias of order %d needs more than the about %.1f distinct temperatures the log "
                                      "holds (%.3g..%.3g %s): the data cannot support it; record a ramp or more "
                                      "plateaus",
                                      o.bias_order, a.distinct_temperatures, xmin, xmax, xunit));

  // 4. The structure (bias order, rate term and its τ, scale-factor order)
  // by blocked cross-validation over time: each of `folds` contiguous blocks
  // is predicted by the fit to the others, scored on its cv_window_s means
  // (the bias stability's τ) where its thermometer lies inside the others'
  // range (an unseen run stays inside the calibrated range).
  const double c = 0.5 * (xmin + xmax), h = 0.5 * (xmax - xmin);
  std::vector<int> orders, sf_orders{-1};
  if (few_temperatures) {
    orders = {1};
  } else if (o.bias_order > 0) {
    orders = {o.bias_order};
  } else {
    for (int m = std::max(0, o.order_selection.min_order); m <= std::min(o.order_selection.max_order, bins_used - 2); ++m)
      orders.push_back(m);
  }
  if (orders.empty() || (!few_temperatures && orders.front() > bins_used - 2)) {
    const int need = orders.empty() ? o.order_selection.min_order : orders.front();
    return failed(a, SeriesStatus::bias_failed,
                  detail::format_text("a bias of order %d needs at least %d distinct temperatures (bins with data); the "
                                      "log has %d: the data cannot support it",
                                      need, need + 2, bins_used));
  }
  if (table) {
    sf_orders.clear();
    if (o.scale_factor_order > 0 || few_temperatures) {
      sf_orders.push_back(few_temperatures ? std::min(std::max(o.scale_factor_order, 1), 1) : o.scale_factor_order);
    } else {
      for (int j = 1; j <= std::max(1, o.max_scale_factor_order); ++j) sf_orders.push_back(j);
    }
  }
  std::vector<double> taus;  // 0: no rate term
  {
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
        return failed(a, SeriesStatus::bad_input,
                      detail::format_text("the rate term's estimator (tau = %g s) needs 3 tau = %g s to start; the log "
                                          "lasts %g s: give a shorter --rate-tau or leave the rate term out",
                                          o.filter_tau_s, 3 * o.filter_tau_s, duration_s));
      taus.push_back(o.filter_tau_s);
    } else {
      for (double t : o.tau_grid_s)
        if (t > 0 && 3 * t <= 0.25 * duration_s) taus.push_back(t);
      if (taus.empty() || (taus.size() == 1 && taus[0] == 0))
        a.rate_term_criterion = "not tried: the log is too short for the estimator's start-up";
    }
    if (taus.empty()) taus.push_back(std::min(o.tau_grid_s.front(), duration_s / 12));  // forced on, short log
  }
  // The held-out windows: consecutive used samples of one fold and one table
  // level without a pause, after the longest start-up tried, so that every
  // structure is scored on the same windows.
  const double tau_max_s = *std::max_element(taus.begin(), taus.end());
  const double t_score = t0 + 3.0 * tau_max_s;
  {
    Window cur;
    bool open = false;
    double dur = 0;
    auto close = [&](std::size_t end) {
      if (open && dur >= 0.5 * o.cv_window_s) {
        cur.end = end;
        const double m = static_cast<double>(cur.m);
        cur.x /= m, cur.y /= m;
        windows.push_back(cur);
      }
      open = false;
    };
    for (std::size_t i = 0; i < n; ++i) {
      // A left-out sample is skipped; a pause, a table step or a new block closes the window.
      if (!use[i] || in.time_s[i] < t_score) continue;
      if (open && (fold_of(in.time_s[i]) != cur.fold || level_of[i] != level_of[cur.begin] ||
                   in.time_s[i] - in.time_s[i - 1] > max_step_s || dur >= o.cv_window_s))
        close(i);
      if (!open) {
        cur = Window{i, i, fold_of(in.time_s[i]), 0, 0, levels[level_of[i]], 0, 0};
        open = true, dur = 0;
      }
      cur.x += x[i], cur.y += in.rate[i], ++cur.m;
      dur += step_s(i);
    }
    close(n);
    win_of.assign(n, -1);
    for (std::size_t k = 0; k < windows.size(); ++k)
      for (std::size_t i = windows[k].begin; i < windows[k].end; ++i)
        if (use[i]) win_of[i] = static_cast<std::int32_t>(k);
  }
  // The thermometer range each fold's training data covers.
  std::vector<double> fold_lo(folds, HUGE_VAL), fold_hi(folds, -HUGE_VAL);
  for (std::size_t i = 0; i < n; i += stride)
    if (use[i]) {
      const std::size_t f = fold_of(in.time_s[i]);
      fold_lo[f] = std::min(fold_lo[f], x[i]), fold_hi[f] = std::max(fold_hi[f], x[i]);
    }
  auto predict = [](const CellFit& f, int order, bool use_r, int sf_order, double xw, double rw, double ref) {
    double p = 0, xp = 1;
    for (int j = 0; j <= order; ++j, xp *= xw) p += f.coef(j) * xp;
    int col = order + 1;
    if (use_r) p += f.coef(col++) * rw;
    xp = 1;
    if (sf_order >= 0)
      for (int j = 0; j <= sf_order; ++j, xp *= xw) p += 1e-6 * ref * f.coef(col++) * xp;
    return p + ref;
  };
  struct Best {
    double score = HUGE_VAL;
    int order = 0, sf = -1, params = 0;
    double tau = 0;
    std::vector<double> fold_mse;  // per held-out block (NaN: not scored)
  };
  std::vector<Best> scored;
  for (double tau : taus) {
    const CellSet s = tau > 0 ? build(tau, t0 + 3.0 * tau) : plain;  // leaves r of τ (tau > 0)
    std::vector<double> wr(windows.size(), 0.0);
    for (std::size_t k = 0; k < windows.size() && tau > 0; ++k) wr[k] = wsum[k] / static_cast<double>(windows[k].m);
    std::vector<std::vector<BinCell>> train(folds);
    for (std::size_t f = 0; f < folds; ++f) train[f] = cells_of(s, f);
    for (int sf : sf_orders)
      for (int m : orders) {
        StructureScore sc{m, sf, tau, NAN};
        double ss = 0;
        std::size_t count = 0;
        std::vector<double> fold_mse(folds, NAN);
        bool ok = true;
        for (std::size_t f = 0; f < folds && ok; ++f) {
          double lo = HUGE_VAL, hi = -HUGE_VAL;
          for (std::size_t g = 0; g < folds; ++g)
            if (g != f) lo = std::min(lo, fold_lo[g]), hi = std::max(hi, fold_hi[g]);
          bool any = false;
          for (const auto& wd : windows) any |= wd.fold == f && wd.x >= lo && wd.x <= hi;
          if (!any) continue;
          const CellFit fit = fit_cells(train[f], m, tau > 0, sf, c, h, few_temperatures);
          if (!fit.ok) {
            ok = false;
            break;
          }
          double fs = 0;
          std::size_t fc = 0;
          for (std::size_t k = 0; k < windows.size(); ++k) {
            const Window& wd = windows[k];
            if (wd.fold != f || wd.x < lo || wd.x > hi) continue;
            const double e = wd.y - predict(fit, m, tau > 0, sf, wd.x, wr[k], wd.ref);
            fs += e * e, ++fc;
          }
          ss += fs, count += fc;
          if (fc > 0) fold_mse[f] = fs / static_cast<double>(fc);
        }
        if (ok && count > 0) sc.cv_rms = std::sqrt(ss / static_cast<double>(count));
        a.structure_scores.push_back(sc);
        if (std::isfinite(sc.cv_rms))
          scored.push_back({sc.cv_rms, m, sf, m + 1 + (tau > 0) + (sf >= 0 ? sf + 1 : 0), tau, fold_mse});
      }
  }
  // The structure with the lowest CV residual, or the simplest one (fewest
  // coefficients, then the lowest score) that it does not beat beyond the
  // blocks' scatter: within cv_tolerance of it, or a paired gain over the
  // held-out blocks under one standard error of its mean (the one-SE rule,
  // Hastie, Tibshirani & Friedman, ESL §7.10, on paired block errors). Slow
  // correlated noise (bias instability over a whole ramp) favours an extra
  // term on a few blocks only (measured: a τ = 1920 s term on the rate-table
  // log, gain 1.7 SE over a quadratic SF with it; 0.4 SE without).
  Best pick;
  const bool scored_any = !scored.empty();
  auto indistinct = [&](const Best& simple, const Best& best) {
    if (simple.score <= best.score * (1 + o.cv_tolerance)) return true;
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
  if (scored_any) {
    const Best best = *std::min_element(scored.begin(), scored.end(), [](const Best& p, const Best& q) { return p.score < q.score; });
    pick = best;
    for (const Best& b : scored)
      if ((b.params < pick.params || (b.params == pick.params && b.score < pick.score)) && indistinct(b, best)) pick = b;
  } else {
    // Too few windows to cross-validate (a short log): the simplest structure.
    pick.order = orders.front(), pick.sf = sf_orders.front(), pick.tau = taus.front();
  }
  a.cv_residual = scored_any ? pick.score : NAN;
  a.selection = scored_any ? detail::format_text("blocked cross-validation over time (%zu blocks, %g s means; the "
                                                 "simplest one the best does not beat by 1 SE of the blocks' gain)",
                                                 folds, o.cv_window_s)
                           : "too few data to cross-validate: the simplest structure";
  const bool with_r = pick.tau > 0;
  const int sf_order = pick.sf;
  a.filter_tau_s = with_r ? pick.tau : 0.0;
  if (with_r) {
    const CellSet s = build(pick.tau, t0 + 3.0 * pick.tau);
    a.cells = cells_of(s, folds);
  } else if (few_temperatures && windows.size() > 2) {
    // At a few temperatures the bins hold one or two cells each: the line
    // is fitted to the window means instead (weighted by their samples),
    // which leaves the degrees of freedom its standard errors need.
    a.cells.clear();
    for (const auto& wd : windows) {
      BinCell cell;
      cell.x = wd.x, cell.rate = wd.y, cell.ref_rate = wd.ref;
      cell.samples = wd.m, cell.bin = bin_of(wd.x);
      for (std::size_t i = wd.begin; i < wd.end; ++i)
        if (use[i]) cell.duration_s += step_s(i);
      cell.std_error = a.noise_sd / std::sqrt(static_cast<double>(cell.samples));
      a.cells.push_back(cell);
    }
  }
  const std::size_t ncell = a.cells.size();
  CellFit fit = fit_cells(a.cells, pick.order, with_r, sf_order, c, h, few_temperatures);
  if (!fit.ok) return failed(a, SeriesStatus::bias_failed, fit.why);
  if (few_temperatures && !with_r && sf_order < 0 && pick.order == 1) {
    // The line itself is the least squares of the used samples (what its
    // author fits to such a log); its covariance stays the window means'
    // (successive samples are not independent).
    long double sx = 0, sy = 0, sxx = 0, sxy = 0, cnt = 0;
    for (std::size_t i = 0; i < n; ++i)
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
  a.bias.order = pick.order;
  a.bias.forced = o.bias_order > 0 || few_temperatures;
  a.bias.criterion = few_temperatures ? "a straight line: too few distinct temperatures for more"
                     : o.bias_order > 0 ? "forced (--bias-order)"
                                        : "cross-validation on " + std::to_string(ncell) + " cells binned in x";
  for (const auto& sc : a.structure_scores)
    if (sc.tau_s == pick.tau && sc.sf_order == pick.sf) {
      const CellFit f = fit_cells(a.cells, sc.order, with_r, sf_order, c, h, few_temperatures);
      a.bias.scores.push_back({sc.order, sc.cv_rms, f.ok ? std::sqrt(f.rss / static_cast<double>(ncell - f.params)) : NAN,
                               NAN});
    }
  if (with_r) {
    const CellFit without = fit_cells(a.cells, a.bias.order, false, sf_order, c, h, few_temperatures);
    a.rate_p_value = without.ok ? f_test_p(without, fit, ncell) : 0.0;
    a.rate_term_criterion = detail::format_text("%s; tau chosen %s; F-test p = %.3g", o.rate_term == TermChoice::on ? "forced" : "kept by cross-validation",
                                                o.filter_tau_s > 0 ? "by --rate-tau" : "by cross-validation", a.rate_p_value);
  } else if (a.rate_term_criterion.empty()) {
    a.rate_term_criterion = "left out by cross-validation";
  }
  a.rate_term = with_r;
  if (few_temperatures)
    a.warnings.push_back(detail::format_text(
        "the log holds about %.1f distinct temperatures (%.3g..%.3g %s): a straight line (order 1), which cannot "
        "show curvature; record a ramp or more plateaus for more",
        a.distinct_temperatures, xmin, xmax, xunit));

  // Unpack.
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
  double ss = 0, chi = 0, tss = 0, ymean = 0;
  for (std::size_t i = 0; i < ncell; ++i) ymean += a.cells[i].rate - a.cells[i].ref_rate;
  ymean /= static_cast<double>(ncell);
  for (std::size_t i = 0; i < ncell; ++i) {
    BinCell& cl = a.cells[i];
    cl.residual = cl.rate - predict(fit, m, with_r, sf_order, cl.x, cl.temp_rate, cl.ref_rate);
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
  // The same windows as the cross-validation, predicted by the final fit.
  if (!windows.empty()) {
    if (with_r) rate_of(a.filter_tau_s);
    double se = 0;
    for (const auto& wd : windows) {
      double rw = 0;
      if (with_r) {
        for (std::size_t i = wd.begin; i < wd.end; ++i)
          if (use[i]) rw += r[i];
        rw /= static_cast<double>(wd.m);
      }
      const double e = wd.y - predict(fit, m, with_r, sf_order, wd.x, rw, wd.ref);
      se += e * e;
    }
    a.in_sample_residual = std::sqrt(se / static_cast<double>(windows.size()));
  }

  // Prediction band over the range.
  const std::size_t bp = std::max<std::size_t>(o.band_points, 2);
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
      const int s0 = m + 1 + (with_r ? 1 : 0);
      p = 1;
      for (int j = 0; j <= sf_order; ++j, p *= b.x) s(s0 + j) = p;
      b.sf_ppm = fit::evaluate_polynomial(a.scale_factor_ppm, b.x);
      b.sf_sigma_ppm = std::sqrt(std::max(0.0, double(s.transpose() * fit.cov * s)));
    }
    a.band.push_back(b);
  }

  if (a.drift > o.drift_ratio) {
    // Which structural choice failed, from the scores and the cells.
    std::string cause;
    const double hc = a.heating.mean - a.cooling.mean;
    const double hc_se = std::sqrt(a.heating.sd * a.heating.sd / static_cast<double>(std::max<std::size_t>(a.heating.cells, 1)) +
                                   a.cooling.sd * a.cooling.sd / static_cast<double>(std::max<std::size_t>(a.cooling.cells, 1)));
    const int top_order = orders.back(), top_sf = sf_orders.back();
    if (few_temperatures) {
      cause = detail::format_text("order: a log at about %.1f distinct temperatures supports a line only; record a "
                                  "ramp or more plateaus",
                                  a.distinct_temperatures);
    } else if (a.heating.cells > 1 && a.cooling.cells > 1 && std::abs(hc) > 3 * hc_se && std::abs(hc) > 3 * a.steady.sd) {
      cause = with_r ? detail::format_text("lag: heating and cooling cells still differ by %.3g with the rate term (tau "
                                           "= %g s): the bias lags the thermometer otherwise; try --rate-tau",
                                           hc, a.filter_tau_s)
                     : detail::format_text("rate term: heating and cooling cells differ by %.3g (hysteresis): try "
                                           "--rate-term on",
                                           hc);
    } else if (sf_order >= 0 && sf_order == top_sf && o.scale_factor_order == 0) {
      cause = detail::format_text("SF: the scale factor took the highest order tried (%d): try --sf-order with more",
                                  sf_order);
    } else if (m == top_order) {
      cause = o.bias_order > 0 ? detail::format_text("order: the bias order %d is forced: try --bias-order auto", m)
                               : detail::format_text("order: the bias took the highest order tried (%d): try "
                                                     "--bias-order %d",
                                                     m, std::min(7, m + 1));
    } else {
      cause = "order, rate term and SF all chose below their limits: the log holds an effect outside the model family";
    }
    const std::string msg = detail::format_text(
        "the fit leaves drift far above the noise: cell residuals are %.1f× their standard errors (rms; max |residual| "
        "%.3g against noise %.3g per sample): the model family does not fit this log; %s",
        a.drift, a.bias.max_residual, a.noise_sd, cause.c_str());
    if (o.strict) return failed(a, SeriesStatus::drift, msg);
    a.warnings.push_back(msg);
  }
  return a;
}
AxisCalibration calibrate_points(std::span<const CalibrationPoint> points, core::ThermometerKind kind,
                                 const SeriesOptions& o) {
  AxisCalibration a;
  a.kind = kind;
  a.method = Method::plateaus;
  a.method_reason = "a table of pre-averaged points";
  std::vector<double> t, y;
  for (const auto& p : points) t.push_back(p.temp_c), y.push_back(p.rate);
  if (kind == core::ThermometerKind::frequency) {
    CalibrationOptions co = o.plateau_calibration;
    co.bias_order = o.bias_order;
    co.order_selection = o.order_selection;
    co.range_widening_sd = 0.0;
    const Calibration cal = calibrate(points, co);
    if (!cal.ok())
      return failed(a, cal.status == CalibrationStatus::thermometer_failed ? SeriesStatus::thermometer_failed
                                                                            : SeriesStatus::bias_failed,
                    cal.message);
    from_plateaus(cal, a);
  } else if (kind == core::ThermometerKind::sensor) {
    std::vector<double> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    const auto distinct = static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    if (distinct < 2)
      return failed(a, SeriesStatus::too_few_temperatures,
                    detail::format_text("need points at 2 or more distinct sensor temperatures; there are %d", distinct));
    fit::FitResult r;
    if (o.bias_order > 0) {
      r = fit::fit_polynomial(t, y, o.bias_order);
      a.bias.order = o.bias_order, a.bias.forced = true, a.bias.criterion = "forced (--bias-order)";
    } else {
      fit::OrderSelectionOptions so = o.order_selection;
      so.max_order = std::min(so.max_order, std::max(so.min_order, distinct - 1));
      fit::OrderSelection sel = fit::select_polynomial_order(t, y, so);
      a.bias.order = sel.order, a.bias.criterion = sel.criterion, a.bias.scores = sel.scores;
      r = sel.fit;
      if (!r.ok() && distinct == 2) {  // a line through two points: no order can be tested
        r = fit::fit_polynomial(t, y, 1);
        a.bias.order = 1, a.bias.criterion = "only order 1 possible with 2 points";
      }
    }
    if (!r.ok())
      return failed(a, SeriesStatus::bias_failed,
                    detail::format_text("bias fit of order %d against the sensor temperature failed: %s", a.bias.order,
                                        r.message.c_str()));
    a.bias.coefficients = r.coefficients, a.bias.std_errors = r.std_errors, a.bias.residuals = r.residuals;
    a.bias.temp_hat_c = t;
    for (double e : r.residuals) a.bias.max_residual = std::max(a.bias.max_residual, std::abs(e));
    a.bias.residual_sd = r.residual_sd, a.bias.r_squared = r.r_squared;
    const std::size_t p = a.bias.std_errors.size();
    a.bias_covariance.assign(p, std::vector<double>(p, 0.0));
    for (std::size_t i = 0; i < p; ++i) a.bias_covariance[i][i] = a.bias.std_errors[i] * a.bias.std_errors[i];
    a.x_min = sorted.front(), a.x_max = sorted.back();
  } else {
    return failed(a, SeriesStatus::bad_input, "a points table needs a temperature: the frequency with a chamber "
                                              "column, or a sensor column");
  }
  for (double e : a.bias.std_errors)
    if (!std::isfinite(e))
      return failed(a, SeriesStatus::bias_failed,
                    detail::format_text("%zu points for %zu coefficients leave no residual degree of freedom: the "
                                        "standard errors cannot be computed; give more points or a lower --bias-order",
                                        points.size(), a.bias.std_errors.size()));
  if (!std::isfinite(a.thermometer.k_std_error) || !std::isfinite(a.thermometer.f0_std_error))
    return failed(a, SeriesStatus::thermometer_failed,
                  detail::format_text("%zu points leave the thermometer f = k·T + f0 no residual degree of freedom: "
                                      "its standard errors cannot be computed; give at least 3 points",
                                      points.size()));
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
