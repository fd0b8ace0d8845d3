// ROS-free simulator entry point: a recording (IMU samples, LiDAR scans with per-point times,
// exact ground truth) for a named scene, trajectory and LiDAR model. The bag writer
// (scripts/simulate) turns a Recording into the message layouts real drivers publish.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "pointwise_lio/core/types.hpp"

namespace pointwise_lio::sim {

struct SimConfig {
  std::string scene = "campus";          ///< campus | warehouse | corridor
  std::string trajectory = "handheld";   ///< handheld | legged | drone | aggressive | loop
  std::string lidar = "ouster_os1_64";   ///< ouster_os1_64 | ouster_os1_128 | velodyne_vlp16 |
                                         ///< livox_avia | livox_mid360 | hesai_xt32
  double duration_s = 20.0;
  std::uint64_t seed = 1;
  bool moving_start = false;             ///< default: a static start of static_start_s
  double static_start_s = 1.0;
  // IMU
  double imu_rate_hz = 200.0;
  double gyro_range_rad_s = 35.0;        ///< per-channel clipping (saturation)
  double accel_range_m_s2 = 78.4532;
  bool accel_in_g = false;               ///< Livox built-in IMUs report in g
  double gyro_noise_rad_s = 0.002;       ///< white noise std per sample
  double accel_noise_m_s2 = 0.02;
  double gyro_bias_walk = 1e-5;          ///< rad/s^2/sqrt(Hz)
  double accel_bias_walk = 1e-4;         ///< m/s^3/sqrt(Hz)
  double imu_time_jitter_s = 0.0;
  double imu_dropout_probability = 0.0;
  bool noise_free = false;               ///< exact IMU and ranges (for tests)
  // LiDAR
  double range_noise_m = 0.01;
  double dropout_probability = 0.01;
  /// T_imu_lidar (maps LiDAR-frame points into the IMU frame).
  Eigen::Vector3d p_imu_lidar = Eigen::Vector3d(0.0, 0.0, 0.05);
  Eigen::Quaterniond q_imu_lidar = Eigen::Quaterniond::Identity();
  double lidar_time_offset_s = 0.0;      ///< LiDAR clock minus IMU clock
  double start_time_s = 1000.0;          ///< absolute time of the first sample
};

struct GroundTruthPose {
  double t = 0.0;
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
};

struct Recording {
  SimConfig config;
  std::vector<core::ImuSample> imu;      ///< in m/s^2 unless config.accel_in_g (then in g)
  std::vector<core::Scan> scans;         ///< per-point absolute times on the LiDAR clock
  std::vector<GroundTruthPose> ground_truth;  ///< IMU frame in the world frame, IMU rate
  double scan_period_s = 0.1;
};

/// Throws std::invalid_argument naming the field for unknown names or bad values.
Recording simulate(const SimConfig& config);

}  // namespace pointwise_lio::sim
