#pragma once
// The gyro noise figures as the file a navigation filter reads, each in
// the units and the time discretisation its code uses (docs/noise-parameters.md
// gives the sources):
//   kalibr    imu.yaml: gyroscope_noise_density = N (rad/s/√Hz, continuous),
//             gyroscope_random_walk = K (rad/s²/√Hz, continuous), update_rate
//             (Kalibr discretises them as N·√rate and K/√rate itself).
//   openvins  kalibr_imu_chain.yaml (imu0: the same keys and units as Kalibr).
//   vins      VINS-Fusion config: gyr_n = N, gyr_w = K (the continuous densities,
//             as its EuRoC configuration takes Kalibr's figures).
//   orbslam3  IMU.NoiseGyro = N (rad/s^0.5), IMU.GyroWalk = K (rad/s^1.5),
//             IMU.Frequency (ORB-SLAM3 multiplies N by √f, divides K by √f).
//   px4       QGroundControl parameter file: EKF2_GYR_NOISE = N/√dt (rad/s),
//             EKF2_GYR_B_NOISE = K/√dt (rad/s²), dt the EKF's prediction step
//             (EKF2_PREDICT_US, 10 ms by default): EKF2 adds (dt·EKF2_GYR_NOISE)²
//             to the delta-angle variance and (dt²·EKF2_GYR_B_NOISE)² to the
//             delta-angle bias variance per step.
//   ardupilot Mission Planner .param: EK3_GYRO_P_NSE = N/√dt (rad/s),
//             EK3_GBIAS_P_NSE = K/√dt (rad/s/s), dt = 12 ms (EKF3's
//             EKF_TARGET_DT), the same per-step forms as PX4.
// One figure per key: the largest axis (a filter takes one for all three),
// the others and the intervals in comments.
#include <string>
#include <string_view>

#include "resotherm/workflow/noise_analysis.hpp"

namespace resotherm::workflow {

enum class FilterFormat { kalibr, openvins, vins, orbslam3, px4, ardupilot };
std::string_view name(FilterFormat f) noexcept;

// The prediction steps the autopilot filters use by default, s.
inline constexpr double px4_ekf2_dt_s = 0.010;       // EKF2_PREDICT_US = 10000
inline constexpr double ardupilot_ekf3_dt_s = 0.012;  // EKF_TARGET_DT

// The file's text. RequestError when a column's unit is unknown (the files
// are in SI: give --unit); io::DataError when no axis shows white noise N.
std::string filter_noise_file(const NoiseAnalysis& a, FilterFormat format);

}  // namespace resotherm::workflow
