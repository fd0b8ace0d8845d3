// What the simulated sensors get wrong, and how it is described: the IMU's error model (white
// noise as a density, platform vibration, bias, scale factor, misalignment) with named presets
// per platform, the IMU mount, and the LiDAR's field imperfections (beam and range calibration,
// clutter, vegetation, moving objects). Everything random is drawn per seed; what was drawn is
// the recording's truth (ImuTruth, LidarTruth), never handed to the estimator.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace pointwise_lio::sim {

/// Platform vibration: narrowband signals of the body (tones with a slowly wandering frequency,
/// shocks), zero-mean with a bounded integral (a few cm/s, sub-mm displacement, a few mrad at
/// most; the ground truth leaves it out). Evaluated at each sample's time, so tones above half
/// the IMU rate alias as on a real IMU without an anti-alias filter. Figures are rms per axis
/// (averaged over the axes).
struct VibrationModel {
  std::string kind = "none";        ///< none | handheld | legged | rotor | engine
  double gyro_standing_rms = 0.0;   ///< rad/s at rest (rotor: hovering; engine: idling)
  double accel_standing_rms = 0.0;  ///< m/s^2 at rest
  double gyro_moving_rms = 0.0;     ///< rad/s at reference_speed, standing floor included
  double accel_moving_rms = 0.0;    ///< m/s^2 at reference_speed, standing floor included
  /// m/s: the part above the standing floor grows with r = speed / reference_speed as
  /// 1.25 r / (r + 0.25) (0 at rest, 0.83 at half, 1 at the reference speed, 1.11 at twice it).
  double reference_speed_m_s = 1.0;
};

/// none | handheld | legged | rotor | engine.
std::vector<std::string> vibrationKinds();

/// The IMU's error model: measured = M (true + vibration) + bias(t) + white noise, then clipping.
struct ImuErrorModel {
  double gyro_noise_density = 1.41421356e-4;   ///< rad/s/sqrt(Hz): sample std = d sqrt(rate)
  double accel_noise_density = 1.41421356e-3;  ///< m/s^2/sqrt(Hz)
  double gyro_bias_walk = 1e-5;                ///< rad/s^2/sqrt(Hz)
  double accel_bias_walk = 1e-4;               ///< m/s^3/sqrt(Hz)
  double gyro_bias_initial = 0.003;            ///< rad/s, std per axis of the turn-on bias
  double accel_bias_initial = 0.03;            ///< m/s^2, std per axis of the turn-on bias
  /// Slow (thermal) drift d (1 - exp(-t / bias_drift_time_s)), d drawn per axis with this std.
  double gyro_bias_drift = 0.0;                ///< rad/s
  double accel_bias_drift = 0.0;               ///< m/s^2
  double bias_drift_time_s = 40.0;             ///< s
  double gyro_scale_error = 0.0;               ///< std per axis (0.003 = 0.3 %)
  double accel_scale_error = 0.0;
  double gyro_misalignment_deg = 0.0;          ///< std of each cross-axis term, deg
  double accel_misalignment_deg = 0.0;
  VibrationModel vibration;
};

/// quiet | handheld | vehicle | drone | legged | legged_vibrating (docs/SIMULATOR.md).
std::vector<std::string> imuPresetNames();
/// Throws std::invalid_argument naming imu_preset for other names.
ImuErrorModel imuPreset(const std::string& name);
/// The preset a trajectory gets by default (imu_preset "auto").
std::string defaultImuPreset(const std::string& trajectory);

/// Expected per-sample std (rms over the axes) of the error at `rate_hz`: white noise and
/// vibration at rest (`moving` false) or at the reference speed (bias changes left out).
double expectedGyroStd(const ImuErrorModel& model, double rate_hz, bool moving);
double expectedAccelStd(const ImuErrorModel& model, double rate_hz, bool moving);

/// Named IMU mounts (none, upside_down, upside_down_yaw90, yaw90, yaw180, yaw270, ...).
std::vector<std::string> imuMountNames();
/// Roll, pitch, yaw (deg) of R_body_imu = Rz(yaw) Ry(pitch) Rx(roll) from a name or
/// "roll,pitch,yaw". Throws std::invalid_argument naming imu_mount.
Eigen::Vector3d imuMountRpyDeg(const std::string& mount);
Eigen::Matrix3d rotationFromRpyDeg(const Eigen::Vector3d& rpy_deg);

/// The LiDAR's field imperfections ("realistic" defaults; LidarErrorModel::ideal() has only
/// the range noise and dropouts of the old simulator).
struct LidarErrorModel {
  double range_noise_m = 0.01;              ///< white range noise std, m
  double dropout_probability = 0.01;        ///< a return is missing
  double beam_elevation_error_deg = 0.06;   ///< std per beam of the true vs nominal elevation
  double beam_azimuth_error_deg = 0.06;     ///< std per beam of the azimuth
  double range_scale_error = 0.001;         ///< reported range = (1 + e) r + beam offset
  double range_offset_m = 0.005;            ///< std per beam of a constant range offset, m
  double near_clutter_probability = 0.001;  ///< per ray: a return 0..3 m away (dust, rain)
  double far_outlier_probability = 0.001;   ///< per hit: a return 5-100 % beyond it (multipath)
  double vegetation_scatter_m = 0.5;        ///< mean depth of returns in foliage (0: hard), m
  bool movers = true;                       ///< pedestrians, cars, forklifts in the scene

  static LidarErrorModel ideal();
};

/// What the IMU model drew and measured (the truth; meta.yaml `truth: imu:`).
struct ImuTruth {
  std::string preset;                      ///< resolved name ("custom" for an explicit model)
  ImuErrorModel model;                     ///< the model actually used (zero when noise-free)
  std::string mount = "none";
  Eigen::Vector3d mount_rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_body_imu = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d gyro_error_matrix = Eigen::Matrix3d::Identity();   ///< scale + misalignment
  Eigen::Matrix3d accel_error_matrix = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gyro_bias_drift = Eigen::Vector3d::Zero();         ///< drawn final drift
  Eigen::Vector3d accel_bias_drift = Eigen::Vector3d::Zero();
  /// Measured per-sample std (rms over axes) of (sample - exact), at rest and at full speed.
  double standing_gyro_std = 0.0, standing_accel_std = 0.0;
  double moving_gyro_std = 0.0, moving_accel_std = 0.0;
  std::size_t standing_samples = 0, moving_samples = 0;
};

/// One moving object as meta.yaml describes it.
struct MoverDescription {
  std::string kind;           ///< pedestrian | car | forklift
  double lateral_offset_m;    ///< from the track, outwards positive
  double speed_m_s;           ///< along its path
  bool loops;                 ///< true: around the track; false: back and forth
};

/// What the LiDAR model drew and counted (meta.yaml `truth: lidar:`).
struct LidarTruth {
  LidarErrorModel model;                       ///< used (zero noise when noise-free)
  std::vector<double> beam_elevation_error_rad;  ///< per ring / line, true - nominal
  std::vector<double> beam_azimuth_error_rad;
  std::vector<double> beam_range_offset_m;
  std::vector<MoverDescription> movers;
  std::size_t clutter_points = 0, outlier_points = 0, vegetation_points = 0, mover_points = 0;
};

}  // namespace pointwise_lio::sim
