// meta.yaml `truth:` block: true extrinsic and time offset, the IMU model with its draws and
// the measured per-sample stds, the LiDAR imperfections with their draws and point counts.
#include "recording_truth.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "yaml_text.hpp"

namespace pointwise_lio::sim::detail {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void writeExtrinsic(std::ostream& out, const Recording& rec) {
  const double angle = rec.q_imu_lidar.angularDistance(rec.q_imu_lidar_nominal) * kRadToDeg;
  out << "  T_imu_lidar:  # true (used to simulate)\n    translation: " << vec(rec.p_imu_lidar)
      << "\n    rotation: " << matrixRowMajor(rec.q_imu_lidar.toRotationMatrix())
      << "\n    quaternion_xyzw: " << quaternionXyzw(rec.q_imu_lidar)
      << "\n  extrinsic_error: {rotation_deg: " << num(angle) << ", translation_m: "
      << num((rec.p_imu_lidar_nominal - rec.p_imu_lidar).norm())
      << "}  # given vs true\n  lidar_time_offset: " << num(rec.config.lidar_time_offset_s)
      << "  # s, LiDAR clock minus IMU clock (LiDAR stamps late when > 0)\n";
}

void writeImuModel(std::ostream& out, const ImuTruth& t, double rate_hz) {
  const ImuErrorModel& m = t.model;
  const VibrationModel& v = m.vibration;
  const double sqrt_rate = std::sqrt(rate_hz);
  out << "  imu:\n    preset: " << t.preset << "\n    mount: {name: \"" << t.mount
      << "\", rpy_deg: " << vec(t.mount_rpy_deg)
      << ", R_body_imu: " << matrixRowMajor(t.R_body_imu) << "}"
      << "\n    noise_density: {gyro: " << num(m.gyro_noise_density)
      << ", accel: " << num(m.accel_noise_density) << "}  # rad/s/sqrt(Hz), m/s^2/sqrt(Hz)"
      << "\n    white_noise_per_sample: {gyro: " << num(m.gyro_noise_density * sqrt_rate)
      << ", accel: " << num(m.accel_noise_density * sqrt_rate) << "}"
      << "\n    bias_walk: {gyro: " << num(m.gyro_bias_walk) << ", accel: "
      << num(m.accel_bias_walk) << "}  # rad/s^2/sqrt(Hz), m/s^3/sqrt(Hz)"
      << "\n    bias_initial_std: {gyro: " << num(m.gyro_bias_initial)
      << ", accel: " << num(m.accel_bias_initial) << "}"
      << "\n    bias_drift: {gyro: " << vec(t.gyro_bias_drift) << ", accel: "
      << vec(t.accel_bias_drift) << ", time_constant: " << num(m.bias_drift_time_s)
      << "}  # d (1 - exp(-t / T)), drawn"
      << "\n    scale_error_std: {gyro: " << num(m.gyro_scale_error)
      << ", accel: " << num(m.accel_scale_error) << "}"
      << "\n    misalignment_std_deg: {gyro: " << num(m.gyro_misalignment_deg)
      << ", accel: " << num(m.accel_misalignment_deg) << "}"
      << "\n    error_matrix:  # measured = M (true + vibration) + bias + noise, row-major"
      << "\n      gyro: " << matrixRowMajor(t.gyro_error_matrix)
      << "\n      accel: " << matrixRowMajor(t.accel_error_matrix)
      << "\n    vibration: {kind: " << v.kind << ", gyro_standing_rms: "
      << num(v.gyro_standing_rms) << ", accel_standing_rms: " << num(v.accel_standing_rms)
      << ", gyro_moving_rms: " << num(v.gyro_moving_rms)
      << ", accel_moving_rms: " << num(v.accel_moving_rms)
      << ", reference_speed: " << num(v.reference_speed_m_s) << "}\n";
}

void writeImuTruth(std::ostream& out, const Recording& rec) {
  const ImuTruth& t = rec.imu_truth;
  const double rate = rec.config.imu_rate_hz;
  writeImuModel(out, t, rate);
  out << "    bias_initial: {gyro: " << vec(rec.gyro_bias_initial)
      << ", accel: " << vec(rec.accel_bias_initial) << "}  # drawn"
      << "\n    expected_per_sample_std:  # white noise + vibration, rms over axes"
      << "\n      standing: {gyro: " << num(expectedGyroStd(t.model, rate, false))
      << ", accel: " << num(expectedAccelStd(t.model, rate, false)) << "}"
      << "\n      moving: {gyro: " << num(expectedGyroStd(t.model, rate, true))
      << ", accel: " << num(expectedAccelStd(t.model, rate, true)) << "}"
      << "\n    measured_per_sample_std:  # of (sample - exact), rms over axes"
      << "\n      standing: {gyro: " << num(t.standing_gyro_std)
      << ", accel: " << num(t.standing_accel_std) << ", samples: " << t.standing_samples << "}"
      << "\n      moving: {gyro: " << num(t.moving_gyro_std)
      << ", accel: " << num(t.moving_accel_std) << ", samples: " << t.moving_samples << "}\n";
}

void writeLidarTruth(std::ostream& out, const LidarTruth& t) {
  const LidarErrorModel& m = t.model;
  out << "  lidar:\n    range_noise: " << num(m.range_noise_m)
      << "\n    dropout_probability: " << num(m.dropout_probability)
      << "\n    beam_error_std_deg: {elevation: " << num(m.beam_elevation_error_deg)
      << ", azimuth: " << num(m.beam_azimuth_error_deg) << "}"
      << "\n    range_scale_error: " << num(m.range_scale_error)
      << "\n    range_offset_std: " << num(m.range_offset_m)
      << "\n    near_clutter_probability: " << num(m.near_clutter_probability)
      << "\n    far_outlier_probability: " << num(m.far_outlier_probability)
      << "\n    vegetation_scatter: " << num(m.vegetation_scatter_m)
      << "\n    beam_elevation_error_deg: " << list(t.beam_elevation_error_rad, kRadToDeg)
      << "  # per ring, true - nominal"
      << "\n    beam_azimuth_error_deg: " << list(t.beam_azimuth_error_rad, kRadToDeg)
      << "\n    beam_range_offset_m: " << list(t.beam_range_offset_m)
      << "\n    points: {vegetation: " << t.vegetation_points << ", movers: " << t.mover_points
      << ", near_clutter: " << t.clutter_points << ", far_outliers: " << t.outlier_points
      << "}\n    movers:";
  if (t.movers.empty()) out << " []";
  for (const MoverDescription& d : t.movers) {
    out << "\n      - {kind: " << d.kind << ", lateral_offset: " << num(d.lateral_offset_m)
        << ", speed: " << num(d.speed_m_s)
        << ", path: " << (d.loops ? "around the track" : "back and forth") << "}";
  }
  out << "\n";
}

}  // namespace

void writeTruthYaml(std::ostream& out, const Recording& rec) {
  out << "truth:  # what the simulator used; the estimator is not told any of it\n";
  writeExtrinsic(out, rec);
  writeImuTruth(out, rec);
  writeLidarTruth(out, rec.lidar_truth);
}

}  // namespace pointwise_lio::sim::detail
