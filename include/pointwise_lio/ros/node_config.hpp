// Settings of the ROS node (frames, outputs, queues), in the `node/` parameter section. Like the
// core config structs, the fields are listed once in visit(), which the parameter loader and the
// start-up log use; validate() throws core::ConfigError naming the parameter.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace pointwise_lio::ros1 {

struct NodeConfig {
  // Frames (REP 105). The odom frame is the estimator's world frame: gravity-aligned, z up,
  // origin at the IMU's first position.
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string imu_frame = "imu_link";
  std::string lidar_frame = "lidar_link";
  /// T_base_imu: maps a point from the IMU frame into the base frame (p_base = R p_imu + t).
  std::vector<double> base_imu_translation = {0.0, 0.0, 0.0};  ///< m, IMU origin in base frame
  std::vector<double> base_imu_rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major 3x3
  bool publish_tf = true;             ///< map->odom, odom->base and the static base->imu->lidar
  /// Odometry is published for every estimate the pipeline emits (every IMU sample by default;
  /// see odometry_every_n_points), at most this often. 0: no cap.
  double odometry_max_rate_hz = 2000.0;
  bool publish_path = true;
  int path_max_poses = 20000;         ///< oldest poses are dropped beyond this
  double path_min_spacing_m = 0.05;   ///< a pose is added once the base moved this far
  bool publish_registered_scan = true;
  double map_publish_period_s = 2.0;  ///< local map publishing period (0: never)
  /// When set, map.pcd and trajectory.tum are written there on shutdown (also on SIGINT and
  /// SIGTERM), and it is the default folder of the save services.
  std::string output_dir;
  int imu_subscriber_queue = 2000;    ///< roscpp subscriber queue lengths (messages)
  int lidar_subscriber_queue = 10;
  int max_pending_imu = 4000;         ///< worker queue bounds; the oldest entry is dropped
  int max_pending_scans = 4;          ///<   and counted when input outpaces processing
  double input_timeout_s = 2.0;       ///< warn when a stream is silent this long
  // Input faults (input_monitor.hpp). Stamps are the header stamps, or arrival times with
  // time_source: receive. The reset thresholds are the core's health/clock_jump_back and
  // health/max_imu_gap, which the node applies to the stamps before they reach the pipeline.
  double imu_gap_warn_s = 0.1;        ///< warn about an IMU gap longer than this
  double imu_rate_drop = 0.5;         ///< warn when the IMU rate falls below this x nominal
  bool check_frames = true;           ///< warn once when a frame_id differs from *_frame
  // Back-end outputs (backend/enable: true; backend_bridge.hpp).
  double corrected_path_period_s = 1.0;  ///< ~corrected_path at most this often, when changed
  double global_map_period_s = 10.0;     ///< ~global_map period (0: never)
  std::string gps_topic = "/gps/fix";    ///< sensor_msgs/NavSatFix (backend/gps/enable: true)

  template <class V>
  void visit(V& v) {
    v("map_frame", map_frame, "", "REP 105 map frame");
    v("odom_frame", odom_frame, "", "REP 105 odom frame (the estimator's world frame)");
    v("base_frame", base_frame, "", "robot body frame");
    v("imu_frame", imu_frame, "", "IMU frame");
    v("lidar_frame", lidar_frame, "", "LiDAR frame");
    v("base_imu_translation", base_imu_translation, "m", "T_base_imu translation [x, y, z]");
    v("base_imu_rotation", base_imu_rotation, "", "T_base_imu rotation, row-major 3x3");
    v("publish_tf", publish_tf, "", "publish map->odom->base and static base->imu->lidar");
    v("odometry_max_rate", odometry_max_rate_hz, "Hz", "odometry publishing cap (0: none)");
    v("publish_path", publish_path, "", "publish nav_msgs/Path");
    v("path_max_poses", path_max_poses, "", "longest published path");
    v("path_min_spacing", path_min_spacing_m, "m", "distance between path poses");
    v("publish_registered_scan", publish_registered_scan, "", "publish scans in the odom frame");
    v("map_publish_period", map_publish_period_s, "s", "local map period (0: never)");
    v("output_dir", output_dir, "", "save map and trajectory here on shutdown (empty: off)");
    v("imu_subscriber_queue", imu_subscriber_queue, "", "IMU subscriber queue length");
    v("lidar_subscriber_queue", lidar_subscriber_queue, "", "LiDAR subscriber queue length");
    v("max_pending_imu", max_pending_imu, "", "IMU samples waiting for the worker");
    v("max_pending_scans", max_pending_scans, "", "scans waiting for the worker");
    v("input_timeout", input_timeout_s, "s", "warn when an input is silent this long");
    v("imu_gap_warn", imu_gap_warn_s, "s", "warn about IMU gaps longer than this");
    v("imu_rate_drop", imu_rate_drop, "", "warn when the IMU rate falls below this x nominal");
    v("check_frames", check_frames, "", "warn when message frame_ids differ from *_frame");
    v("corrected_path_period", corrected_path_period_s, "s",
      "back-end: corrected path at most this often, when it changed");
    v("global_map_period", global_map_period_s, "s", "back-end: global map period (0: never)");
    v("gps_topic", gps_topic, "", "back-end: sensor_msgs/NavSatFix topic (backend/gps/enable)");
  }
  /// Throws core::ConfigError naming the parameter (node/<name>).
  void validate() const;

  Eigen::Isometry3d T_base_imu() const;
};

}  // namespace pointwise_lio::ros1
