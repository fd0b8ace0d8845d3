#include "pointwise_lio/core/config.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::core {
namespace {

// One check mechanism for every parameter (param_check.hpp): name, value, the allowed range.
template <class T>
void require(bool ok, const char* name, const T& value, const char* expected) {
  requireParam(ok, name, value, expected);
}

void requirePositive(const char* name, double value) {
  require(std::isfinite(value) && value > 0.0, name, value, "a finite value > 0");
}

void requireNonNegative(const char* name, double value) {
  require(std::isfinite(value) && value >= 0.0, name, value, "a finite value >= 0");
}

}  // namespace

void ImuConfig::validate() const {
  require(accel_unit == "auto" || accel_unit == "m/s^2" || accel_unit == "g", "imu/accel_unit",
          accel_unit, "one of: auto, m/s^2, g");
  require(std::isfinite(gyro_range_rad_s), "imu/gyro_range", gyro_range_rad_s, "a finite value");
  require(std::isfinite(accel_range_m_s2), "imu/accel_range", accel_range_m_s2, "a finite value");
  require(saturation_margin > 0.5 && saturation_margin <= 1.0, "imu/saturation_margin",
          saturation_margin, "a fraction in (0.5, 1]");
  requirePositive("imu/gyro_noise", gyro_noise_rad_s);
  requirePositive("imu/accel_noise", accel_noise_m_s2);
  requireNonNegative("imu/gyro_bias_walk", gyro_bias_walk);
  requireNonNegative("imu/accel_bias_walk", accel_bias_walk);
  require(gravity_m_s2 > 9.7 && gravity_m_s2 < 9.9, "imu/gravity", gravity_m_s2,
          "a value in (9.7, 9.9) m/s^2");
  require(noise_window_s >= 0.5 && noise_window_s <= 600.0, "imu/noise_window", noise_window_s,
          "a value in [0.5, 600] s");
}

void LidarConfig::validate() const {
  require(extrinsic_translation.size() == 3, "lidar/extrinsic_translation",
          extrinsic_translation.size(), "3 values [x, y, z] in m");
  require(extrinsic_rotation.size() == 9, "lidar/extrinsic_rotation", extrinsic_rotation.size(),
          "9 values (row-major 3x3 rotation matrix)");
  for (double value : extrinsic_translation) {
    require(std::isfinite(value), "lidar/extrinsic_translation", value, "finite values");
  }
  const Eigen::Matrix3d R = R_imu_lidar();
  const double orthogonality_error = (R * R.transpose() - Eigen::Matrix3d::Identity()).norm();
  require(R.allFinite() && orthogonality_error < 1e-3 && R.determinant() > 0.0,
          "lidar/extrinsic_rotation", orthogonality_error,
          "a proper rotation matrix (R R^T = I within 1e-3, det = +1)");
  require(std::isfinite(time_offset_s) && std::abs(time_offset_s) < 1.0, "lidar/time_offset",
          time_offset_s, "|offset| < 1 s");
  requireNonNegative("lidar/min_range", min_range_m);
  require(max_range_m > min_range_m, "lidar/max_range", max_range_m, "a value > lidar/min_range");
  require(point_stride >= 1, "lidar/point_stride", point_stride, "an integer >= 1");
  requireNonNegative("lidar/downsample_voxel", downsample_voxel_m);
  require(max_points_per_scan >= 0, "lidar/max_points_per_scan", max_points_per_scan,
          "an integer >= 0 (0: no limit)");
  requirePositive("lidar/point_noise", point_noise_m);
}

Eigen::Matrix3d LidarConfig::R_imu_lidar() const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (extrinsic_rotation.size() == 9) {
    R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(extrinsic_rotation.data());
  }
  return R;
}

Eigen::Vector3d LidarConfig::p_imu_lidar() const {
  if (extrinsic_translation.size() != 3) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(extrinsic_translation[0], extrinsic_translation[1],
                         extrinsic_translation[2]);
}

void FilterConfig::validate() const {
  requirePositive("filter/omega_process_noise", omega_process_noise);
  requirePositive("filter/acc_process_noise", acc_process_noise);
  require(saturated_process_noise_scale >= 1.0 && saturated_process_noise_scale <= 1000.0,
          "filter/saturated_process_noise_scale", saturated_process_noise_scale,
          "a value in [1, 1000]");
  require(std::isfinite(covariance_batch_s) && covariance_batch_s >= 0.0 &&
              covariance_batch_s <= 0.005,
          "filter/covariance_batch", covariance_batch_s, "a value in [0, 0.005] s");
  require(knn >= 3 && knn <= 20, "filter/knn", knn, "an integer in [3, 20]");
  requirePositive("filter/max_neighbor_distance", max_neighbor_distance_m);
  requirePositive("filter/plane_threshold", plane_threshold_m);
  requirePositive("filter/max_residual", max_residual_m);
  require(residual_gate_sigma >= 1.0, "filter/residual_gate_sigma", residual_gate_sigma,
          "a value >= 1");
  require(std::isfinite(extrinsic_rotation_std_rad) && extrinsic_rotation_std_rad > 0.0 &&
              extrinsic_rotation_std_rad <= 0.5,
          "filter/extrinsic_rotation_std", extrinsic_rotation_std_rad, "a value in (0, 0.5] rad");
  require(std::isfinite(extrinsic_translation_std_m) && extrinsic_translation_std_m > 0.0 &&
              extrinsic_translation_std_m <= 1.0,
          "filter/extrinsic_translation_std", extrinsic_translation_std_m, "a value in (0, 1] m");
  requireNonNegative("filter/extrinsic_rotation_walk", extrinsic_rotation_walk);
  requireNonNegative("filter/extrinsic_translation_walk", extrinsic_translation_walk);
  require(std::isfinite(time_offset_std_s) && time_offset_std_s > 0.0 && time_offset_std_s <= 0.05,
          "filter/time_offset_std", time_offset_std_s, "a value in (0, 0.05] s");
  requireNonNegative("filter/time_offset_walk", time_offset_walk);
}

void MapConfig::validate() const {
  tree.validate();
  requirePositive("map/window_size", window_size_m);
  require(window_move_threshold_m > 0.0 && window_move_threshold_m < 0.5 * window_size_m,
          "map/window_move_threshold", window_move_threshold_m,
          "a value in (0, map/window_size / 2)");
}

void InitConfig::validate() const {
  require(static_duration_s >= 0.05 && static_duration_s <= 10.0, "init/static_duration",
          static_duration_s, "a value in [0.05, 10] s");
  requireNonNegative("init/max_static_rotation", max_static_rotation_rad);
  requireNonNegative("init/max_static_velocity_change", max_static_velocity_change_m_s);
  require(static_noise_sigmas >= 1.0 && static_noise_sigmas <= 10.0, "init/static_noise_sigmas",
          static_noise_sigmas, "a value in [1, 10]");
  require(min_samples >= 2 && min_samples <= 10000, "init/min_samples", min_samples,
          "an integer in [2, 10000]");
  require(accel_unit_tolerance > 0.05 && accel_unit_tolerance <= 0.5, "init/accel_unit_tolerance",
          accel_unit_tolerance, "a fraction in (0.05, 0.5] (wider bands overlap between units)");
  requirePositive("init/static_rotation_std", static_rotation_std_rad);
  requirePositive("init/static_velocity_std", static_velocity_std_m_s);
  requirePositive("init/static_gravity_std", static_gravity_std_m_s2);
  requirePositive("init/accel_bias_std", accel_bias_std_m_s2);
  requirePositive("init/moving_rotation_std", moving_rotation_std_rad);
  requirePositive("init/moving_velocity_std", moving_velocity_std_m_s);
  requirePositive("init/moving_gyro_bias_std", moving_gyro_bias_std_rad_s);
  requirePositive("init/moving_gravity_std", moving_gravity_std_m_s2);
  require(bootstrap_max_replays >= 0 && bootstrap_max_replays <= 20, "init/bootstrap_max_replays",
          bootstrap_max_replays, "an integer in [0, 20] (0: no bootstrap replay)");
  requirePositive("init/bootstrap_converged_velocity", bootstrap_converged_velocity_m_s);
  require(bootstrap_max_span_s > 0.0 && bootstrap_max_span_s <= 30.0, "init/bootstrap_max_span",
          bootstrap_max_span_s, "a value in (0, 30] s");
  require(bootstrap_max_scans >= 1 && bootstrap_max_scans <= 1000, "init/bootstrap_max_scans",
          bootstrap_max_scans, "an integer in [1, 1000]");
  requirePositive("init/static_max_velocity", static_max_velocity_m_s);
  require(static_check_span_s > 0.0 && static_check_span_s <= bootstrap_max_span_s,
          "init/static_check_span", static_check_span_s,
          "a value in (0, init/bootstrap_max_span] s");
}

void PipelineConfig::validate() const {
  imu.validate();
  lidar.validate();
  filter.validate();
  map.validate();
  init.validate();
  health.validate();
  require(odometry_every_n_points >= 0, "odometry_every_n_points", odometry_every_n_points,
          "an integer >= 0");
  require(max_lidar_wait_s > 0.0 && max_lidar_wait_s <= 5.0, "max_lidar_wait", max_lidar_wait_s,
          "a value in (0, 5] s");
}

}  // namespace pointwise_lio::core
