#include "resotherm/workflow/filter_noise_file.hpp"

#include <fmt/core.h>

#include <cmath>

#include "resotherm/io/data_error.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {
namespace {

using analysis::NoiseTerm;

// One key's figure: the largest axis, and a line per axis for the comments.
struct KeyFigure {
  double value_si = 0;      // continuous density, SI
  std::string axis;         // whose it is
  bool bound = false;       // no axis shows the term: an upper bound from the curve
  std::string per_axis;     // comment lines
};

KeyFigure key_figure(const NoiseAnalysis& a, NoiseTerm t, const std::string& comment) {
  KeyFigure k;
  for (const NoiseAxis& axis : a.axes) {
    if (axis.kind == AxisKind::constant) {
      k.per_axis += fmt::format("{}   {}: constant axis, no figure\n", comment, axis.column);
      continue;
    }
    const auto& f = (*axis.fit)[t];
    const double si = si_factor(axis);
    if (axis.shows(t)) {
      k.per_axis += fmt::format("{}   {}: {:.5g} [{:g} %: {:.5g}, {:.5g}] {} (tau {:.3g}..{:.3g} s)\n", comment,
                                axis.column, f.value * si, 100 * a.request.confidence, f.low * si, f.high * si,
                                si_unit(t), f.tau_min_s, f.tau_max_s);
      if (k.bound || f.value * si > k.value_si) k = {f.value * si, axis.column, false, k.per_axis};
      continue;
    }
    // Not shown: the largest the curve allows (the whole variance at the
    // longest τ for K, at the shortest for N).
    const analysis::NoiseModelFit& fit = *axis.fit;
    const double tau = t == NoiseTerm::rate_random_walk ? fit.tau_s.back() : fit.tau_s.front();
    const double s = t == NoiseTerm::rate_random_walk ? fit.measured_deviation.back() : fit.measured_deviation.front();
    const double bound =
        (t == NoiseTerm::rate_random_walk ? std::sqrt(3 * s * s / tau) : std::sqrt(s * s * tau)) * si;
    k.per_axis += fmt::format("{}   {}: does not show; at most about {:.5g} {}\n", comment, axis.column, bound, si_unit(t));
    if (k.axis.empty() || (k.bound && bound > k.value_si)) k = {bound, axis.column, true, k.per_axis};
  }
  return k;
}

std::string header(const NoiseAnalysis& a, const std::string& c, std::string_view target) {
  std::string cols;
  for (const NoiseAxis& axis : a.axes) cols += (cols.empty() ? "" : ",") + axis.column;
  return fmt::format(
      "{} {} gyro noise from resotherm noise: {} columns {} ({:.6g} Hz)\n"
      "{} Noise model fitted to the whole overlapping Allan variance curve (IEEE Std 952 Annex C terms;\n"
      "{} generalised least squares, Jurado et al. NAVIGATION 2019). N: white rate noise density (angle\n"
      "{} random walk), K: rate random walk, both continuous-time. The figures are the sensor's alone, no margin:\n"
      "{} a filter usually needs more (vibration, scale factor, timing); see docs/noise-parameters.md.\n",
      c, target, io::shown_path(a.input), cols, a.rate_hz(), c, c, c, c);
}

std::string key_comment(const KeyFigure& k, const std::string& c, const char* what) {
  std::string out = fmt::format("{} {}: the largest axis ({}){}; per axis:\n", c, what, k.axis,
                                k.bound ? " - NO AXIS SHOWS IT: an upper bound from the longest tau, not a measurement" : "");
  return out + k.per_axis;
}

}  // namespace

std::string_view name(FilterFormat f) noexcept {
  switch (f) {
    case FilterFormat::kalibr: return "kalibr";
    case FilterFormat::openvins: return "openvins";
    case FilterFormat::vins: return "vins";
    case FilterFormat::orbslam3: return "orbslam3";
    case FilterFormat::px4: return "px4";
    case FilterFormat::ardupilot: return "ardupilot";
  }
  return "";
}

std::string filter_noise_file(const NoiseAnalysis& a, FilterFormat format) {
  bool any = false;
  for (const NoiseAxis& axis : a.axes) {
    if (si_factor(axis) <= 0)
      throw RequestError(fmt::format("column '{}': its unit is not known (the {} file is in rad/s): give --unit "
                                     "dps, dph, mdps or radps, or name the column with that suffix",
                                     axis.column, name(format)));
    any = any || axis.kind != AxisKind::constant;
  }
  if (!any)
    throw io::DataError(
        fmt::format("{}: every axis is constant: no noise figures", io::shown_path(a.input)));
  const bool yaml = format != FilterFormat::px4 && format != FilterFormat::ardupilot;
  const std::string c = "#";
  const KeyFigure n = key_figure(a, NoiseTerm::angle_random_walk, c);
  const KeyFigure k = key_figure(a, NoiseTerm::rate_random_walk, c);
  if (n.bound)
    throw io::DataError(fmt::format("{}: no axis shows white noise (angle random walk N): no noise density to write",
                                    io::shown_path(a.input)));
  const double rate = a.rate_hz();
  std::string out;
  if (yaml && format != FilterFormat::kalibr) out += "%YAML:1.0\n---\n";  // OpenCV FileStorage
  switch (format) {
    case FilterFormat::kalibr:
    case FilterFormat::openvins: {
      const bool ov = format == FilterFormat::openvins;
      out += header(a, c, ov ? "OpenVINS kalibr_imu_chain.yaml" : "Kalibr imu.yaml");
      out += c + " Kalibr's units (wiki, IMU Noise Model): gyroscope_noise_density rad/s/sqrt(Hz), gyroscope_random_walk\n" +
             c + " rad/s^2/sqrt(Hz), continuous-time; it discretises them itself: sigma_d = N*sqrt(update_rate),\n" + c +
             " sigma_bd = K/sqrt(update_rate). " + (ov ? "OpenVINS reads the same keys and units under imu0.\n" : "\n");
      out += c + " Accelerometer keys (accelerometer_noise_density, accelerometer_random_walk) and rostopic are not\n" +
             c + " written: run resotherm noise on the accelerometer columns for them.\n";
      out += key_comment(n, c, "gyroscope_noise_density");
      out += key_comment(k, c, "gyroscope_random_walk");
      const std::string ind = ov ? "  " : "";
      if (ov) out += "imu0:\n";
      out += fmt::format("{}gyroscope_noise_density: {:.6e}\n", ind, n.value_si);
      out += fmt::format("{}gyroscope_random_walk: {:.6e}\n", ind, k.value_si);
      out += fmt::format("{}update_rate: {:.6g}\n", ind, rate);
      break;
    }
    case FilterFormat::vins:
      out += header(a, c, "VINS-Fusion config");
      out += c + " gyr_n, gyr_w: VINS-Fusion's configs call them the gyro 'measurement noise' and 'bias random walk\n" + c +
             " noise' standard deviations; its EuRoC configuration sets gyr_n 0.01, gyr_w 1e-4 for the ADIS16448 whose\n" + c +
             " Kalibr figures are 1.7e-4 rad/s/sqrt(Hz), 1.9e-5 rad/s^2/sqrt(Hz): the continuous densities are written\n" + c +
             " here, as Kalibr's, and any inflation is the user's tuning.\n";
      out += key_comment(n, c, "gyr_n");
      out += key_comment(k, c, "gyr_w");
      out += fmt::format("gyr_n: {:.6e}\n", n.value_si);
      out += fmt::format("gyr_w: {:.6e}\n", k.value_si);
      break;
    case FilterFormat::orbslam3:
      out += header(a, c, "ORB-SLAM3 settings");
      out += c + " IMU.NoiseGyro rad/s^0.5 (= rad/s/sqrt(Hz)) and IMU.GyroWalk rad/s^1.5 (= rad/s^2/sqrt(Hz)), continuous;\n" +
             c + " ORB-SLAM3 (Tracking::ParseIMUParamFile) discretises them as NoiseGyro*sqrt(IMU.Frequency) and\n" + c +
             " GyroWalk/sqrt(IMU.Frequency).\n";
      out += key_comment(n, c, "IMU.NoiseGyro");
      out += key_comment(k, c, "IMU.GyroWalk");
      out += fmt::format("IMU.NoiseGyro: {:.6e}\n", n.value_si);
      out += fmt::format("IMU.GyroWalk: {:.6e}\n", k.value_si);
      out += fmt::format("IMU.Frequency: {:.6g}\n", rate);
      break;
    case FilterFormat::px4:
    case FilterFormat::ardupilot: {
      const bool px4 = format == FilterFormat::px4;
      const double dt = px4 ? px4_ekf2_dt_s : ardupilot_ekf3_dt_s;
      const double noise = n.value_si / std::sqrt(dt), bias = k.value_si / std::sqrt(dt);
      const char* pn = px4 ? "EKF2_GYR_NOISE" : "EK3_GYRO_P_NSE";
      const char* pb = px4 ? "EKF2_GYR_B_NOISE" : "EK3_GBIAS_P_NSE";
      out += header(a, c, px4 ? "PX4 EKF2 parameters (QGroundControl parameter file)" : "ArduPilot EKF3 parameters");
      out += fmt::format(
          "{0} {1} (rad/s) and {2} ({3}) are per-step standard deviations: the EKF adds (dt*{1})^2 to the\n"
          "{0} delta-angle variance and (dt^2*{2})^2 to the delta-angle bias variance each prediction step dt\n"
          "{0} ({4}). For white noise of density N the angle over dt has variance N^2*dt, so {1} = N/sqrt(dt);\n"
          "{0} a rate random walk K moves the delta-angle bias by K*dt^1.5, so {2} = K/sqrt(dt); dt = {5:g} s.\n"
          "{0} The defaults (0.015 rad/s and 0.001 {3}) carry a large margin over the sensor's figures for\n"
          "{0} vibration and model errors: a lower value makes the filter trust the gyro more.\n",
          c, pn, pb, px4 ? "rad/s^2" : "rad/s/s",
          px4 ? "PX4 EKF2 covariance.cpp; dt = EKF2_PREDICT_US, 10000 us by default"
              : "ArduPilot AP_NavEKF3_core CovariancePrediction; dt = EKF_TARGET_DT",
          dt);
      out += key_comment(n, c, (std::string(pn) + " = N/sqrt(dt), from N").c_str());
      out += key_comment(k, c, (std::string(pb) + " = K/sqrt(dt), from K").c_str());
      if (px4) {
        out += "# Vehicle-Id\tComponent-Id\tName\tValue\tType\n";
        out += fmt::format("1\t1\t{}\t{:.6e}\t9\n", pn, noise);
        out += fmt::format("1\t1\t{}\t{:.6e}\t9\n", pb, bias);
      } else {
        out += fmt::format("{},{:.6e}\n", pn, noise);
        out += fmt::format("{},{:.6e}\n", pb, bias);
      }
      break;
    }
  }
  return out;
}

}  // namespace resotherm::workflow
