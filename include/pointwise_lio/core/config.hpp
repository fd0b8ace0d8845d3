// Configuration of the estimator core. One plain struct per module, defaults and units in the
// declaration. Each struct lists its fields once in visit(), which the ROS parameter loader, the
// offline runner's YAML loader, `--set name=value` overrides and the start-up log all use, so a
// new field needs no change anywhere else. validate() throws ConfigError naming the parameter.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "pointwise_lio/core/health.hpp"
#include "pointwise_lio/core/ikd_tree.hpp"

namespace pointwise_lio::core {

/// Thrown by validate(); what() names the parameter, the value and the allowed range.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A Visitor is any callable object with overloads
//   void operator()(const char* name, T& value, const char* unit, const char* doc)
// for T in {bool, int, double, std::string, std::vector<double>}; sections are visited
// with v.section("imu", imu_config).

struct ImuConfig {
  /// Unit of ImuSample::accel_imu as fed to the pipeline: "m/s^2", "g" or "auto" (detected at
  /// initialisation from the norm at rest, or the first samples on a moving start).
  std::string accel_unit = "auto";
  double gyro_range_rad_s = 35.0;      ///< per-axis full scale; <= 0: no saturation check
  double accel_range_m_s2 = 78.4532;   ///< per-axis full scale (8 g); <= 0: no check
  /// A channel whose |reading| >= saturation_margin * range is saturated and left out.
  double saturation_margin = 0.99;
  bool saturation_check = true;
  /// A saturated reading bounds the rate from below (the truth is at least the limit): a
  /// prediction inside the range is pulled to the limit.
  bool saturation_bound = true;
  double gyro_noise_rad_s = 0.01;      ///< white noise std of one gyro sample
  double accel_noise_m_s2 = 0.1;       ///< white noise std of one accel sample
  double gyro_bias_walk = 1e-4;        ///< rad/s^2/sqrt(Hz)
  double accel_bias_walk = 1e-3;       ///< m/s^3/sqrt(Hz)
  double gravity_m_s2 = 9.81;          ///< local gravity magnitude
  /// Learn the white noise of each axis from the data (imu_noise.hpp); gyro_noise and
  /// accel_noise are then only the prior used before the first estimate.
  bool estimate_noise = true;
  double noise_window_s = 5.0;         ///< time constant of the online noise estimate

  template <class V>
  void visit(V& v) {
    v("accel_unit", accel_unit, "", "unit of the accelerometer: m/s^2, g or auto");
    v("gyro_range", gyro_range_rad_s, "rad/s", "per-axis gyro full scale (<=0: unknown)");
    v("accel_range", accel_range_m_s2, "m/s^2", "per-axis accel full scale (<=0: unknown)");
    v("saturation_margin", saturation_margin, "", "fraction of the range that counts as saturated");
    v("saturation_check", saturation_check, "", "leave saturated channels out of the update");
    v("saturation_bound", saturation_bound, "",
      "a saturated reading pulls a prediction inside the range to the limit");
    v("gyro_noise", gyro_noise_rad_s, "rad/s",
      "gyro white noise std per sample (a prior with imu/estimate_noise)");
    v("accel_noise", accel_noise_m_s2, "m/s^2",
      "accel white noise std per sample (a prior with imu/estimate_noise)");
    v("gyro_bias_walk", gyro_bias_walk, "rad/s^2/sqrt(Hz)", "gyro bias random walk");
    v("accel_bias_walk", accel_bias_walk, "m/s^3/sqrt(Hz)", "accel bias random walk");
    v("gravity", gravity_m_s2, "m/s^2", "local gravity magnitude");
    v("estimate_noise", estimate_noise, "",
      "learn the per-axis white noise online (gyro_noise, accel_noise: priors)");
    v("noise_window", noise_window_s, "s", "time constant of the online noise estimate");
  }
  void validate() const;
};

struct LidarConfig {
  /// T_imu_lidar: maps a point from the LiDAR frame into the IMU frame (p_imu = R p_lidar + t).
  std::vector<double> extrinsic_translation = {0.0, 0.0, 0.0};   ///< m, LiDAR origin in IMU frame
  /// Rotation R_imu_lidar as a row-major 3x3 matrix (9 values).
  std::vector<double> extrinsic_rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double time_offset_s = 0.0;   ///< added to LiDAR point times to put them on the IMU clock
  double min_range_m = 0.5;
  double max_range_m = 150.0;
  int point_stride = 1;         ///< keep every n-th point before downsampling
  double downsample_voxel_m = 0.5;  ///< per-scan voxel downsampling (0: off); keeps point times
  /// After downsampling, at most this many points per scan, chosen evenly (0: no limit). Bounds
  /// the CPU per scan in large open scenes without thinning small indoor ones.
  int max_points_per_scan = 5000;
  /// Std of the point-to-plane residual. Larger than the range noise on purpose: it also covers
  /// the map's errors, which are correlated over the thousands of points of a scan.
  double point_noise_m = 0.2;

  template <class V>
  void visit(V& v) {
    v("extrinsic_translation", extrinsic_translation, "m", "T_imu_lidar translation [x, y, z]");
    v("extrinsic_rotation", extrinsic_rotation, "", "T_imu_lidar rotation, row-major 3x3");
    v("time_offset", time_offset_s, "s", "added to LiDAR times to reach the IMU clock");
    v("min_range", min_range_m, "m", "points closer than this are dropped");
    v("max_range", max_range_m, "m", "points farther than this are dropped");
    v("point_stride", point_stride, "", "keep every n-th point");
    v("downsample_voxel", downsample_voxel_m, "m", "per-scan voxel size (0: off)");
    v("max_points_per_scan", max_points_per_scan, "", "points kept per scan at most (0: all)");
    v("point_noise", point_noise_m, "m", "point-to-plane residual std");
  }
  void validate() const;
  Eigen::Matrix3d R_imu_lidar() const;
  Eigen::Vector3d p_imu_lidar() const;
};

struct FilterConfig {
  double omega_process_noise = 10.0;  ///< angular acceleration std, rad/s^2/sqrt(Hz)
  double acc_process_noise = 10.0;    ///< jerk std, m/s^3/sqrt(Hz)
  /// Factor on the two above for an axis whose IMU channel is saturated: beyond the range the
  /// rate can change faster than the sensor shows, and only the LiDAR points can follow it.
  double saturated_process_noise_scale = 10.0;
  /// The covariance follows the mean once per this much propagated time (and before each IMU
  /// update); 0: with every point time. Points a few microseconds apart (one laser firing after
  /// another) would otherwise each pay a full covariance propagation.
  double covariance_batch_s = 0.0005;
  int knn = 5;                        ///< neighbours for the plane fit
  double max_neighbor_distance_m = 1.5;
  double plane_threshold_m = 0.1;     ///< max point-to-fitted-plane distance of the neighbours
  double max_residual_m = 0.5;        ///< points with a larger residual are rejected
  /// Points whose residual exceeds this many innovation standard deviations are rejected.
  double residual_gate_sigma = 4.0;
  /// Estimate T_imu_lidar online (6 more states, starting from lidar/extrinsic_*). Needs rotation
  /// about at least two axes to become observable.
  bool estimate_extrinsic = false;
  double extrinsic_rotation_std_rad = 0.05;  ///< initial std of the extrinsic rotation, per axis
  double extrinsic_translation_std_m = 0.05;  ///< initial std of the extrinsic translation
  double extrinsic_rotation_walk = 0.0;       ///< rad/sqrt(s); 0: the extrinsic is constant
  double extrinsic_translation_walk = 0.0;    ///< m/sqrt(s); 0: constant
  /// Estimate the residual LiDAR-IMU time offset online (one more state, starting from
  /// lidar/time_offset): a LiDAR whose stamps are a few ms off the IMU's drags every point by the
  /// sensor's motion over that time. Observable while the sensor moves or turns.
  bool estimate_time_offset = false;
  double time_offset_std_s = 0.01;            ///< s: initial std of the estimated time offset
  double time_offset_walk = 0.0;              ///< s/sqrt(s); 0: constant

  template <class V>
  void visit(V& v) {
    v("omega_process_noise", omega_process_noise, "rad/s^2/sqrt(Hz)", "angular rate random walk");
    v("acc_process_noise", acc_process_noise, "m/s^3/sqrt(Hz)", "acceleration random walk");
    v("saturated_process_noise_scale", saturated_process_noise_scale, "",
      "factor on the omega / acc random walk of an axis whose IMU channel is saturated");
    v("covariance_batch", covariance_batch_s, "s",
      "propagate the covariance once per this much time between IMU samples (0: every point)");
    v("knn", knn, "", "neighbours for the plane fit");
    v("max_neighbor_distance", max_neighbor_distance_m, "m", "farthest neighbour used");
    v("plane_threshold", plane_threshold_m, "m", "planarity: max neighbour distance to plane");
    v("max_residual", max_residual_m, "m", "larger point-to-plane residuals are rejected");
    v("residual_gate_sigma", residual_gate_sigma, "", "reject residuals beyond this many sigma");
    v("estimate_extrinsic", estimate_extrinsic, "", "estimate T_imu_lidar online");
    v("extrinsic_rotation_std", extrinsic_rotation_std_rad, "rad",
      "initial std of the estimated extrinsic rotation");
    v("extrinsic_translation_std", extrinsic_translation_std_m, "m",
      "initial std of the estimated extrinsic translation");
    v("extrinsic_rotation_walk", extrinsic_rotation_walk, "rad/sqrt(s)",
      "random walk of the estimated extrinsic rotation (0: constant)");
    v("extrinsic_translation_walk", extrinsic_translation_walk, "m/sqrt(s)",
      "random walk of the estimated extrinsic translation (0: constant)");
    v("estimate_time_offset", estimate_time_offset, "",
      "estimate the residual LiDAR-IMU time offset online");
    v("time_offset_std", time_offset_std_s, "s", "initial std of the estimated time offset");
    v("time_offset_walk", time_offset_walk, "s/sqrt(s)",
      "random walk of the estimated time offset (0: constant)");
  }
  void validate() const;
};

struct MapConfig {
  IkdTreeConfig tree;
  double window_size_m = 200.0;  ///< edge of the cubic local-map window centred on the sensor
  double window_move_threshold_m = 20.0;  ///< window moves when the sensor is this near a face

  template <class V>
  void visit(V& v) {
    v("voxel_size", tree.voxel_size_m, "m", "map voxel thinning on insert");
    v("window_size", window_size_m, "m", "edge of the local-map cube");
    v("window_move_threshold", window_move_threshold_m, "m", "distance to a face that moves it");
  }
  void validate() const;
};

struct InitConfig {
  double static_duration_s = 0.5;      ///< IMU data collected for static initialisation
  // Stationarity (stationarity.hpp): over the window, the integrated rotation and velocity
  // change stay within noise_sigmas * sigma * sqrt(T dt) of white noise of the measured
  // per-sample std, plus these allowances. A vibrating robot that stands still is static.
  double max_static_rotation_rad = 0.005;     ///< rad
  double max_static_velocity_change_m_s = 0.02;  ///< m/s
  double static_noise_sigmas = 3.0;
  bool allow_moving_start = true;      ///< initialise from a moving start instead of failing
  int min_samples = 10;                ///< IMU samples needed in the window at least
  /// Accel unit detection / check: the mean specific force must be within this fraction of
  /// 1 g (or of imu/gravity m/s^2).
  double accel_unit_tolerance = 0.4;
  double static_rotation_std_rad = 0.01;    ///< initial tilt std of a static start, per axis
  double static_velocity_std_m_s = 0.01;    ///< initial velocity std of a static start
  /// Initial gravity std of a static start: how far the map may still correct the tilt that an
  /// initial accel bias puts into the static gravity estimate.
  double static_gravity_std_m_s2 = 1e-3;
  double accel_bias_std_m_s2 = 0.05;        ///< initial accel bias std (both starts)
  // Initial std of a moving start (a static start's come from the window's statistics).
  double moving_rotation_std_rad = 0.2;     ///< per axis
  double moving_velocity_std_m_s = 1.0;     ///< per axis
  double moving_gyro_bias_std_rad_s = 0.02;
  double moving_gravity_std_m_s2 = 0.5;     ///< gravity left free so the map can align it
  // Moving-start bootstrap (docs/ESTIMATOR.md): initial velocity from the first map matches.
  int bootstrap_max_replays = 4;              ///< replays of the start at most
  double bootstrap_converged_velocity_m_s = 0.05;  ///< a smaller correction ends the bootstrap
  double bootstrap_max_span_s = 5.0;          ///< inputs kept at most this long after the start
  int bootstrap_max_scans = 100;              ///< and at most this many scans
  /// A start the IMU took as static, whose first map matches show a velocity above this, is
  /// re-initialised as a moving start (a constant-velocity start looks static to the IMU).
  double static_max_velocity_m_s = 0.03;
  /// The map check of a static start is made only within this time after the start and while
  /// the IMU still shows rest; later (the first scans did not match, the robot started moving)
  /// the start is taken as the static start the IMU saw and is never redone.
  double static_check_span_s = 1.0;

  template <class V>
  void visit(V& v) {
    v("static_duration", static_duration_s, "s", "IMU data used for static initialisation");
    v("max_static_rotation", max_static_rotation_rad, "rad",
      "rotation over the window beyond the noise band that still counts as static");
    v("max_static_velocity_change", max_static_velocity_change_m_s, "m/s",
      "velocity change over the window beyond the noise band that still counts as static");
    v("static_noise_sigmas", static_noise_sigmas, "",
      "width of the noise band of the stationarity test (sigma sqrt(T dt))");
    v("allow_moving_start", allow_moving_start, "", "initialise while moving");
    v("min_samples", min_samples, "", "IMU samples needed for initialisation at least");
    v("accel_unit_tolerance", accel_unit_tolerance, "",
      "allowed relative deviation of the mean specific force from gravity");
    v("static_rotation_std", static_rotation_std_rad, "rad", "initial rotation std, static start");
    v("static_velocity_std", static_velocity_std_m_s, "m/s", "initial velocity std, static start");
    v("static_gravity_std", static_gravity_std_m_s2, "m/s^2", "initial gravity std, static start");
    v("accel_bias_std", accel_bias_std_m_s2, "m/s^2", "initial accel bias std");
    v("moving_rotation_std", moving_rotation_std_rad, "rad", "initial rotation std, moving start");
    v("moving_velocity_std", moving_velocity_std_m_s, "m/s", "initial velocity std, moving start");
    v("moving_gyro_bias_std", moving_gyro_bias_std_rad_s, "rad/s",
      "initial gyro bias std, moving start");
    v("moving_gravity_std", moving_gravity_std_m_s2, "m/s^2", "initial gravity std, moving start");
    v("bootstrap_max_replays", bootstrap_max_replays, "", "moving-start replays at most");
    v("bootstrap_converged_velocity", bootstrap_converged_velocity_m_s, "m/s",
      "velocity correction that ends the moving-start bootstrap");
    v("bootstrap_max_span", bootstrap_max_span_s, "s", "inputs kept for the bootstrap at most");
    v("bootstrap_max_scans", bootstrap_max_scans, "", "scans kept for the bootstrap at most");
    v("static_max_velocity", static_max_velocity_m_s, "m/s",
      "map-measured velocity above which a static-looking start is treated as moving");
    v("static_check_span", static_check_span_s, "s",
      "the map check of a static start is made within this time after the start at most");
  }
  void validate() const;
};

struct PipelineConfig {
  ImuConfig imu;
  LidarConfig lidar;
  FilterConfig filter;
  MapConfig map;
  InitConfig init;
  HealthConfig health;  ///< divergence and time-anomaly handling (health.hpp)
  /// Emit odometry after every IMU sample (always) and additionally every n fused points
  /// (0 = IMU rate only).
  int odometry_every_n_points = 0;
  /// IMU data is held back until LiDAR data covers the same time, at most this long; beyond it
  /// the filter runs on the IMU alone (a LiDAR gap) and later points older than that are late.
  double max_lidar_wait_s = 0.5;

  template <class V>
  void visit(V& v) {
    v.section("imu", imu);
    v.section("lidar", lidar);
    v.section("filter", filter);
    v.section("map", map);
    v.section("init", init);
    v.section("health", health);
    v("odometry_every_n_points", odometry_every_n_points, "",
      "also publish odometry every n fused points (0: IMU rate)");
    v("max_lidar_wait", max_lidar_wait_s, "s", "longest wait for LiDAR data before running on IMU");
  }
  void validate() const;
};

}  // namespace pointwise_lio::core
