#include "resotherm/calib/series_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "format_text.hpp"
#include "resotherm/fit/f_distribution.hpp"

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
CellFit fit_cells(const std::vector<BinCell>& cells, int order, bool use_r, int sf_order, double c, double h) {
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

// Round 1's plateau calibration into an AxisCalibration.
void from_plateaus(const Calibration& cal, AxisCalibration& a) {
  a.thermometer = cal.thermometer;
  a.bias = cal.bias;
  const std::size_t p = cal.bias.std_errors.size();
  a.bias_covariance.assign(p, std::vector<double>(p, 0.0));
  for (std::size_t i = 0; i < p; ++i) a.bias_covariance[i][i] = cal.bias.std_errors[i] * cal.bias.std_errors[i];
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

AxisCalibration calibrate_series(const SeriesInput& in, const SeriesOptions& o) {
  AxisCalibration a;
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

  // 2. The method.
  a.method = Method::ramp;
  if (a.kind == K::frequency && o.method != Method::ramp && !table) {
    a.plateaus = detect_plateaus({in.time_s, in.chamber_temp_c, in.freq_hz, in.rate}, o.plateau);
    // Only plateaus whose frequency settled count: round 1's fallback to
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
  a.filter_tau_s = o.filter_tau_s;
  const std::vector<double> r = causal_temperature_rate(in.time_s, x, o.filter_tau_s);

  // Samples used: after the estimator's start-up (3 τ), away from table steps.
  std::vector<char> use(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (in.time_s[i] < in.time_s[0] + 3.0 * o.filter_tau_s) use[i] = 0;
    if (!std::isfinite(in.rate[i])) return failed(a, SeriesStatus::bad_input, "a rate value is not finite");
  }
  if (table) {
    double last_change = -HUGE_VAL;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0 && in.ref_rate[i] != in.ref_rate[i - 1]) last_change = in.time_s[i];
      if (in.time_s[i] - last_change < o.table_settle_s) use[i] = 0;
    }
  }
  // Robust statistics from at most ~10⁶ samples (a stride through long logs).
  const std::size_t stride = std::max<std::size_t>(1, n / 1'000'000);
  double xmin = HUGE_VAL, xmax = -HUGE_VAL, fmin = HUGE_VAL, fmax = -HUGE_VAL;
  std::vector<double> absr;
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (use[i]) {
      ++used;
      xmin = std::min(xmin, x[i]), xmax = std::max(xmax, x[i]);
      if (!in.freq_hz.empty()) fmin = std::min(fmin, in.freq_hz[i]), fmax = std::max(fmax, in.freq_hz[i]);
      if (i % stride == 0) absr.push_back(std::abs(r[i]));
    }
  if (used < 10 || absr.empty() || !(xmax > xmin))
    return failed(a, SeriesStatus::too_few_temperatures, "the thermometer variable does not change over the log");
  a.x_min = xmin, a.x_max = xmax;
  if (a.kind == K::frequency) a.temp_hat_min_c = xmin, a.temp_hat_max_c = xmax;
  if (!in.freq_hz.empty()) a.freq_min_hz = fmin, a.freq_max_hz = fmax;
  std::nth_element(absr.begin(), absr.begin() + static_cast<std::ptrdiff_t>(absr.size() * 95 / 100), absr.end());
  const double r_thr = o.direction_threshold * absr[absr.size() * 95 / 100];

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

  // 3. Cells: a flat accumulator indexed by (bin, direction, table level).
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
  struct Acc { double x = 0, y = 0, r = 0, dur = 0; std::size_t m = 0; };
  std::vector<Acc> acc(nb * 3 * nl);
  std::vector<double> bin_time(nb, 0.0);
  std::size_t level = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const double xi = x[i];
    const auto b = std::min(nb - 1, static_cast<std::size_t>((xi - xmin) / w));
    const std::size_t dir = r[i] > r_thr ? 2 : (r[i] < -r_thr ? 0 : 1);
    if (table && in.ref_rate[i] != levels[level])
      level = static_cast<std::size_t>(std::find(levels.begin(), levels.end(), in.ref_rate[i]) - levels.begin());
    Acc& c = acc[(b * 3 + dir) * nl + level];
    const double dt = i + 1 < n ? in.time_s[i + 1] - in.time_s[i] : in.time_s[i] - in.time_s[i - 1];
    c.x += xi, c.y += in.rate[i], c.r += r[i], c.dur += dt, ++c.m;
    bin_time[b] += dt;
  }
  // Effective distinct temperatures: perplexity of the time spent per bin.
  {
    const double total = std::accumulate(bin_time.begin(), bin_time.end(), 0.0);
    double h = 0;
    for (double t : bin_time)
      if (t > 0) h -= t / total * std::log(t / total);
    a.distinct_temperatures = std::exp(h);
  }
  std::vector<char> bin_used(nb, 0);
  for (std::size_t k = 0; k < acc.size(); ++k) {
    const Acc& c = acc[k];
    if (c.m == 0 || c.dur < o.min_cell_s) continue;
    BinCell cell;
    cell.bin = k / (3 * nl);
    cell.direction = static_cast<int>((k / nl) % 3) - 1;
    const double cm = static_cast<double>(c.m);
    cell.x = c.x / cm, cell.rate = c.y / cm, cell.temp_rate = c.r / cm, cell.ref_rate = levels[k % nl];
    cell.duration_s = c.dur, cell.samples = c.m;
    cell.std_error = a.noise_sd / std::sqrt(cm);
    a.cells.push_back(cell);
    bin_used[cell.bin] = 1;
  }
  const int bins_used = static_cast<int>(std::count(bin_used.begin(), bin_used.end(), 1));
  const char* xunit = a.kind == K::none ? "Hz" : "°C";
  if (a.distinct_temperatures < o.min_distinct_temperatures || bins_used < 3)
    return failed(a, SeriesStatus::too_few_temperatures,
                  detail::format_text("too few distinct temperatures: the log spends its time at about %.1f distinct "
                                      "values of the thermometer (%.3g..%.3g %s in %zu bins, %d with data); a model "
                                      "needs at least %.0f: record a ramp or more plateaus",
                                      a.distinct_temperatures, xmin, xmax, xunit, nb, bins_used,
                                      o.min_distinct_temperatures));

  // 4. Order and rate term.
  const double c = 0.5 * (xmin + xmax), h = 0.5 * (xmax - xmin);
  const int sf_order = table ? o.scale_factor_order : -1;
  bool r_candidate = o.rate_term != TermChoice::off;
  {
    bool heat = false, cool = false;
    for (const auto& cl : a.cells) heat |= cl.direction > 0, cool |= cl.direction < 0;
    if (o.rate_term == TermChoice::automatic && !(heat && cool)) {
      r_candidate = false;
      a.rate_term_criterion = "not tried: the log does not both heat and cool";
    }
  }
  const std::size_t ncell = a.cells.size();
  const int max_by_data = bins_used - 2;
  auto choose = [&](bool use_r, CellFit& chosen, std::string& why) -> bool {
    if (o.bias_order > 0) {
      if (o.bias_order > max_by_data) {
        why = detail::format_text("a bias of order %d needs at least %d distinct temperatures (bins with data); the log "
                                  "has %d: the data cannot support it",
                                  o.bias_order, o.bias_order + 2, bins_used);
        return false;
      }
      chosen = fit_cells(a.cells, o.bias_order, use_r, sf_order, c, h);
      a.bias.order = o.bias_order, a.bias.forced = true, a.bias.criterion = "forced (--bias-order)";
      if (!chosen.ok) why = chosen.why;
      return chosen.ok;
    }
    const int lo = std::max(0, o.order_selection.min_order);
    const int hi = std::min(o.order_selection.max_order, max_by_data);
    std::vector<CellFit> fits;
    std::vector<int> orders;
    for (int m = lo; m <= hi; ++m) {
      CellFit f = fit_cells(a.cells, m, use_r, sf_order, c, h);
      if (!f.ok) break;
      fits.push_back(std::move(f));
      orders.push_back(m);
    }
    if (fits.empty()) {
      why = "no bias order could be fitted to the binned log";
      return false;
    }
    a.bias.scores.clear();
    std::size_t pick = fits.size() - 1;
    for (std::size_t i = 0; i < fits.size(); ++i) {
      double pmin = 1.0;
      for (std::size_t j = i + 1; j < fits.size(); ++j) pmin = std::min(pmin, f_test_p(fits[i], fits[j], ncell));
      a.bias.scores.push_back({orders[i], NAN, std::sqrt(fits[i].rss / static_cast<double>(ncell - fits[i].params)), pmin});
      if (pmin >= o.order_selection.alpha && pick == fits.size() - 1 && i < pick) pick = i;
    }
    for (std::size_t i = 0; i < fits.size(); ++i) {
      if (a.bias.scores[i].p_value >= o.order_selection.alpha) {
        pick = i;
        break;
      }
    }
    a.bias.order = orders[pick];
    a.bias.forced = false;
    a.bias.criterion = detail::format_text("F-test on %zu cells binned in x (alpha %.3g)", ncell, o.order_selection.alpha);
    chosen = std::move(fits[pick]);
    return true;
  };
  CellFit fit;
  std::string why;
  if (!choose(r_candidate, fit, why)) return failed(a, SeriesStatus::bias_failed, why);
  bool with_r = r_candidate;
  if (r_candidate) {
    const CellFit without = fit_cells(a.cells, a.bias.order, false, sf_order, c, h);
    a.rate_p_value = without.ok ? f_test_p(without, fit, ncell) : 0.0;
    if (o.rate_term == TermChoice::automatic && a.rate_p_value >= o.order_selection.alpha) {
      with_r = false;
      a.rate_term_criterion = detail::format_text("F-test p = %.3g ≥ %.3g: left out", a.rate_p_value, o.order_selection.alpha);
      if (!choose(false, fit, why)) return failed(a, SeriesStatus::bias_failed, why);
    } else {
      a.rate_term_criterion = o.rate_term == TermChoice::on ? "forced"
                                                            : detail::format_text("F-test p = %.3g < %.3g: kept",
                                                                                  a.rate_p_value, o.order_selection.alpha);
    }
  } else if (o.rate_term == TermChoice::off) {
    a.rate_term_criterion = "off";
  }
  a.rate_term = with_r;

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
    cl.residual = fit.residuals(static_cast<Eigen::Index>(i));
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
    const std::string msg = detail::format_text(
        "the fit leaves drift far above the noise: cell residuals are %.1f× their standard errors (rms; max |residual| "
        "%.3g against noise %.3g per sample): the model family does not fit this log",
        a.drift, a.bias.max_residual, a.noise_sd);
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
