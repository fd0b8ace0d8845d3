// The odometry pipeline: feed IMU samples and LiDAR scans in any arrival order, call process(),
// get the odometry after every measurement and one report per scan. No ROS, no logging: results
// are returned as structs, and the caller (ROS adapter, offline runner, tests) reports them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/core/imu_noise.hpp"
#include "pointwise_lio/core/types.hpp"

namespace pointwise_lio::core {

/// The estimate at one instant: the IMU frame in the world frame (world = gravity-aligned frame
/// of the first pose, z up).
struct Odometry {
  double t = 0.0;
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();       ///< m/s
  Eigen::Vector3d omega_imu = Eigen::Vector3d::Zero();     ///< rad/s, bias-free
  Eigen::Vector3d acc_imu = Eigen::Vector3d::Zero();       ///< m/s^2 specific force, bias-free
  /// Covariance of [rotation error (rad, world frame), position (m)], 6x6.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Identity();
  /// Covariance of [v_world (m/s), omega_imu (rad/s)], 6x6.
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

/// What happened to one scan.
struct ScanReport {
  double stamp = 0.0;            ///< header stamp of the scan
  double t_first = 0.0;          ///< first point time (s)
  double t_last = 0.0;           ///< last point time (s)
  std::size_t points_in = 0;     ///< points in the message
  std::size_t points_filtered = 0;  ///< dropped by range / NaN filters
  std::size_t points_used = 0;   ///< after downsampling
  std::size_t points_fused = 0;  ///< produced a point-to-plane update
  std::size_t points_rejected = 0;  ///< residual too large
  std::size_t points_mapped_only = 0;  ///< no valid plane: mapped with the predicted pose
  std::size_t points_before_init = 0;  ///< skipped: older than the end of initialisation
  std::size_t points_late = 0;   ///< dropped: older than data already fused
  std::size_t imu_samples = 0;   ///< IMU samples fused during the scan
  std::size_t saturated_gyro_channels = 0;   ///< channel-samples left out
  std::size_t saturated_accel_channels = 0;
  double cpu_ms = 0.0;           ///< thread CPU time spent on this scan's points
  std::size_t map_size = 0;      ///< live map points after the scan
  double median_abs_residual_m = 0.0;  ///< of a sample of the matched points (0: none sampled)
  /// Divergence found at the end of this scan (kNone: healthy); its points were not mapped.
  HealthFault fault = HealthFault::kNone;
  /// Fused and mapped points of the scan in the world frame, each with its own pose.
  std::vector<Eigen::Vector3f> points_world;
};

enum class InitState { kWaitingForImu, kCollecting, kInitialized, kFailed };

struct InitStatus {
  InitState state = InitState::kWaitingForImu;
  bool static_start = false;
  double accel_scale = 1.0;      ///< factor applied to raw accel (9.81 when detected as g)
  std::string accel_unit;        ///< "m/s^2" or "g" once decided
  std::string message;           ///< human-readable reason, always set
};

/// Everything process() produced since the last call.
struct ProcessOutput {
  std::vector<Odometry> odometry;  ///< after every IMU sample (and every n points if configured)
  std::vector<ScanReport> scans;   ///< scans completed
  /// Restores, resets and rejected scans since the last call (log them, throttled).
  std::vector<HealthEvent> health_events;
};

/// Counters for bad or late input, for diagnostics.
struct InputCounters {
  std::size_t imu_received = 0;
  std::size_t imu_dropped_out_of_order = 0;  ///< older than data already processed
  std::size_t imu_dropped_invalid = 0;       ///< NaN / Inf
  std::size_t scans_received = 0;
  std::size_t points_dropped_late = 0;       ///< older than data already processed
  std::size_t points_dropped_invalid = 0;
  std::size_t points_dropped_time = 0;       ///< time far from the IMU stream (health/)
};

/// The LiDAR-IMU time offset: lidar/time_offset plus, with filter/estimate_time_offset, the
/// online estimate of what is left (a point stamped t was measured at t + configured + estimated).
struct LidarTimeOffset {
  double configured_s = 0.0;
  double estimated_s = 0.0;  ///< 0 when not estimated
  double std_s = 0.0;        ///< 0 when not estimated
};

class Pipeline {
 public:
  /// Throws ConfigError when the config is invalid.
  explicit Pipeline(PipelineConfig config);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  void addImu(const ImuSample& sample);
  void addScan(const Scan& scan);
  /// Fuses every buffered measurement whose time is covered by IMU data, in time order.
  ProcessOutput process();
  /// Like process(), but also fuses the remaining points at the end of the data (end of bag).
  ProcessOutput flush();

  /// Clears state and map; keeps the config.
  void reset();

  const InitStatus& initStatus() const;
  const InputCounters& inputCounters() const;
  /// Divergence / time-anomaly totals and the latest event; survives reset().
  const HealthReport& health() const;
  bool hasOdometry() const;
  Odometry latestOdometry() const;
  std::vector<Eigen::Vector3f> mapPoints() const;  ///< live local-map points, world frame
  std::size_t mapSize() const;
  const PipelineConfig& config() const;
  /// Per-axis IMU noise the filter uses now: learned online (imu/estimate_noise), else the
  /// configured imu/gyro_noise and imu/accel_noise.
  ImuNoise imuNoise() const;
  /// T_imu_lidar in use: the online estimate with filter/estimate_extrinsic, else the configured.
  Eigen::Isometry3d T_imu_lidar() const;
  /// Covariance of [rotation (rad, LiDAR frame), translation (m)] of that estimate (0 if fixed).
  Eigen::Matrix<double, 6, 6> extrinsicCovariance() const;
  LidarTimeOffset lidarTimeOffset() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pointwise_lio::core
