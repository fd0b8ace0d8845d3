// The optional back-end: keyframes from the odometry, loop closure, a pose graph (Ceres) with
// odometry, loop, gravity and GPS factors, and the correction T_map_odom that makes the
// odometry globally consistent while it stays smooth at IMU rate. ROS-free. Feed it what
// core::Pipeline::process() returns; with `threaded` the loop search and the optimisation run
// in a background thread, otherwise inside addScan() (deterministic, for the offline runner
// and the tests).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "pointwise_lio/backend/keyframes.hpp"
#include "pointwise_lio/backend/loop_detector.hpp"
#include "pointwise_lio/backend/pose_graph.hpp"
#include "pointwise_lio/backend/types.hpp"
#include "pointwise_lio/core/pipeline.hpp"

namespace pointwise_lio::backend {

struct GpsConfig {
  bool enable = false;
  /// Antenna position in the IMU frame (m).
  std::vector<double> lever_arm = {0.0, 0.0, 0.0};
  /// Fixes whose horizontal std is above this are ignored (m).
  double max_horizontal_sigma_m = 5.0;
  /// Floor on the fix covariance (m std), for receivers that report it too small.
  double min_sigma_m = 0.05;
  /// Std used for a fix that carries no covariance (NavSatFix COVARIANCE_TYPE_UNKNOWN) (m).
  double default_sigma_m = 2.0;
  /// T_map_enu is initialised once the fixes span this distance (m); no GPS factor before.
  double min_alignment_distance_m = 10.0;
  /// A fix is tied to the odometry only when a pose exists within this time of it (s).
  double max_time_offset_s = 0.2;
  /// After new GPS factors the graph is optimised at most once per this much fix time (s).
  double min_optimize_interval_s = 1.0;

  template <class V>
  void visit(V& v) {
    v("enable", enable, "", "use GPS fixes");
    v("lever_arm", lever_arm, "m", "antenna position in the IMU frame [x, y, z]");
    v("max_horizontal_sigma", max_horizontal_sigma_m, "m", "ignore fixes less certain than this");
    v("min_sigma", min_sigma_m, "m", "floor on the fixes' std");
    v("default_sigma", default_sigma_m, "m", "std of a fix without covariance");
    v("min_alignment_distance", min_alignment_distance_m, "m",
      "fixes must span this before GPS factors are used");
    v("max_time_offset", max_time_offset_s, "s", "largest fix-to-pose time difference");
    v("min_optimize_interval", min_optimize_interval_s, "s",
      "shortest fix time between optimisations triggered by GPS");
  }
  void validate() const;
};

struct BackendConfig {
  bool enable = false;              ///< off by default: pure odometry
  bool threaded = true;             ///< loop search + optimisation in a background thread
  double global_map_voxel_m = 0.3;  ///< voxel of globalMap()
  /// Odometry kept for the poses of scans and GPS fixes (s of data; older fixes are dropped).
  double odometry_buffer_s = 10.0;
  /// Rotation drift odometry edges allow per metre travelled (rad/m), added like
  /// graph/odometry_drift_per_m is for translation.
  double odometry_rotation_drift_per_m = 1e-3;
  KeyframeConfig keyframe;
  LoopConfig loop;
  PoseGraphConfig graph;
  GpsConfig gps;

  template <class V>
  void visit(V& v) {
    v("enable", enable, "", "run the back-end (keyframes, loop closure, pose graph)");
    v("threaded", threaded, "", "optimise in a background thread");
    v("global_map_voxel", global_map_voxel_m, "m", "voxel size of the corrected global map");
    v("odometry_buffer", odometry_buffer_s, "s", "odometry kept for scan and GPS fix poses");
    v("odometry_rotation_drift_per_m", odometry_rotation_drift_per_m, "rad/m",
      "rotation std added to odometry edges per metre travelled");
    v.section("keyframe", keyframe);
    v.section("loop", loop);
    v.section("graph", graph);
    v.section("gps", gps);
  }
  void validate() const;
};

struct BackendStats {
  std::size_t keyframes = 0;
  std::size_t loops_accepted = 0;
  std::size_t gps_fixes_used = 0;
  std::size_t gps_fixes_rejected = 0;
  std::size_t optimizations = 0;
  double last_solve_ms = 0.0;
  int last_solve_iterations = 0;
  bool last_solve_converged = false;
  double last_solve_final_cost = 0.0;
  std::size_t keyframe_points = 0;     ///< points held by all keyframes (memory: 12 B each)
  std::size_t scans_without_pose = 0;  ///< scans skipped: no odometry around their t_last
  bool gps_aligned = false;            ///< T_map_enu initialised
  LoopDetectorStats loop;
};

class Backend {
 public:
  /// Throws core::ConfigError when the config is invalid.
  explicit Backend(BackendConfig config);
  ~Backend();  ///< stops and joins the background thread
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  /// Feed everything one Pipeline::process()/flush() returned (odometry first, then scans).
  void add(const core::ProcessOutput& output);
  void addOdometry(const core::Odometry& odometry);
  void addScan(const core::ScanReport& scan);
  void addGps(const GpsFix& fix);

  /// Waits until the background thread has processed everything fed so far.
  void waitIdle();
  /// Drops keyframes, graph and correction (after a pipeline reset: a new odom frame).
  void reset();

  /// The latest correction: map <- odom (identity until a loop or GPS moves the graph).
  Eigen::Isometry3d T_map_odom() const;
  /// T_map_imu of an odometry pose at time t: the correction of the keyframe at or before t
  /// applied to T_odom_imu (the corrected full-rate trajectory).
  Eigen::Isometry3d correct(double t, const Eigen::Isometry3d& T_odom_imu) const;
  std::vector<CorrectedPose> keyframePoses() const;
  std::vector<LoopClosure> loops() const;
  /// The keyframes' points at their corrected poses, voxel-downsampled, map frame.
  std::vector<Eigen::Vector3f> globalMap() const;
  /// T_map_enu once GPS is aligned (false before).
  bool mapFromEnu(Eigen::Isometry3d* T_map_enu) const;
  BackendStats stats() const;
  const BackendConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pointwise_lio::backend
