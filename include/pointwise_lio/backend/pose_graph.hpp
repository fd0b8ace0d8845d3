// Pose graph on SE(3), solved with Ceres (quaternion + translation on Ceres' Manifold API).
// Nodes are keyframe poses T_map_imu. Factors:
//  - relative poses (odometry between consecutive keyframes, loop closures; loops with a
//    robust loss) with a 6x6 information in [rotation (rad), translation (m)] of the later
//    pose in the earlier frame's tangent space: r = Log(T_ij_meas^-1 * T_i^-1 * T_j);
//  - a gravity prior per node: the up direction seen by the filter (R_odom_imu^T z) stays
//    the up direction of the corrected pose (roll and pitch are observable, yaw is not);
//  - GPS positions: the antenna position of a node (plus an odometry offset to the fix time)
//    equals T_map_enu * p_enu, with T_map_enu a yaw + translation estimated with the graph.
// The first node is held fixed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "pointwise_lio/backend/types.hpp"

namespace pointwise_lio::backend {

struct PoseGraphConfig {
  int max_iterations = 50;
  double loop_robust_scale = 1.0;        ///< Cauchy loss scale of loop residuals (whitened)
  double odometry_min_rotation_sigma_rad = 1e-3;   ///< floor of odometry edge std
  double odometry_min_translation_sigma_m = 1e-2;
  /// Drift the odometry edges allow per metre travelled (added to the filter's covariance).
  double odometry_drift_per_m = 0.01;
  double gravity_prior_sigma_rad = 0.01; ///< std of roll/pitch of each node (<= 0: no prior)
  double gps_robust_scale = 3.0;         ///< Huber scale of GPS residuals (whitened)

  template <class V>
  void visit(V& v) {
    v("max_iterations", max_iterations, "", "Ceres iterations per optimisation");
    v("loop_robust_scale", loop_robust_scale, "", "Cauchy scale of loop edges (whitened units)");
    v("odometry_min_rotation_sigma", odometry_min_rotation_sigma_rad, "rad",
      "floor of the odometry edges' rotation std");
    v("odometry_min_translation_sigma", odometry_min_translation_sigma_m, "m",
      "floor of the odometry edges' translation std");
    v("odometry_drift_per_m", odometry_drift_per_m, "1",
      "std added to odometry edges per metre travelled");
    v("gravity_prior_sigma", gravity_prior_sigma_rad, "rad", "roll/pitch prior std (<=0: off)");
    v("gps_robust_scale", gps_robust_scale, "", "Huber scale of GPS residuals (whitened units)");
  }
  void validate() const;
};

struct PoseGraphSummary {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double solve_ms = 0.0;
};

class PoseGraph {
 public:
  explicit PoseGraph(PoseGraphConfig config);
  ~PoseGraph();
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;

  /// Adds node `id` (ids need not be contiguous) with its initial estimate.
  void addNode(int id, const Eigen::Isometry3d& T_map_imu);
  void addOdometryEdge(int from, int to, const Eigen::Isometry3d& T_from_to,
                       const Matrix6d& information);
  void addLoopEdge(int from, int to, const Eigen::Isometry3d& T_from_to,
                   const Matrix6d& information);
  /// up_imu: the gravity-opposite unit vector in the node's IMU frame (R_odom_imu^T * z).
  void addGravityPrior(int id, const Eigen::Vector3d& up_imu);
  /// The antenna at p_node_antenna (node IMU frame: the odometry offset to the fix time plus
  /// the lever arm) was at p_enu with the given covariance.
  void addGps(int id, const Eigen::Vector3d& p_node_antenna, const Eigen::Vector3d& p_enu,
              const Eigen::Matrix3d& covariance_enu);
  /// Initial T_map_enu (yaw about z + translation); GPS factors need one before optimise().
  void setMapFromEnu(const Eigen::Isometry3d& T_map_enu);
  bool hasMapFromEnu() const;

  PoseGraphSummary optimize();

  bool hasNode(int id) const;
  Eigen::Isometry3d pose(int id) const;
  std::vector<int> nodeIds() const;
  Eigen::Isometry3d T_map_enu() const;
  std::size_t loopEdgeCount() const;
  std::size_t gpsFactorCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pointwise_lio::backend
