// Pose graph on SE(3), solved with Ceres (quaternion + translation on Ceres' Manifold API).
// Nodes are keyframe poses T_map_imu. Factors:
//  - relative poses (odometry between consecutive keyframes, loop closures; loops with a
//    robust loss) with a 6x6 information in [rotation (rad), translation (m)] of the later
//    pose in the earlier frame's tangent space: with T_e = T_ij_meas^-1 * T_i^-1 * T_j,
//    e = [Log(R_e); p_e] (the SO(3) x R^3 tangent, equal to the SE(3) Log to first order),
//    r = U e with U^T U = information. So the information is that of the error rotation
//    vector and the translation error both expressed in the frame of the measured pose j;
//  - a gravity prior per node: the up direction seen by the filter (R_odom_imu^T z) stays
//    the up direction of the corrected pose (roll and pitch are observable, yaw is not);
//  - GPS positions: the antenna position of a node (plus an odometry offset to the fix time)
//    equals T_map_enu * p_enu, with T_map_enu a yaw + translation estimated with the graph.
// The first node added is held fixed: it anchors the map frame, also with GPS, where T_map_enu
// is estimated (its yaw is then the first node's heading in ENU, known as well as the GPS
// near the start and the odometry tying it to the rest determine it). Not thread-safe: one
// thread adds and optimises (the Backend's worker). Invalid input (unknown node, non-SPD
// information or covariance, non-finite pose, duplicate id) throws std::invalid_argument.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <vector>

#include "pointwise_lio/backend/types.hpp"

namespace pointwise_lio::backend {

struct PoseGraphConfig {
  int max_iterations = 50;
  /// Cauchy scale of loop residuals (whitened). A loop whose closure asks more of the odometry
  /// than ~scale^2 log(residual) in whitened cost is let go: 1 drops true loops after a few
  /// metres of drift (measured, pose_graph_loop_test); 3 keeps them and still rejects false ones.
  double loop_robust_scale = 3.0;
  /// Graduated robust loss: optimize() first solves with the loop Cauchy scale 4^n times
  /// larger and shrinks it by 4 per stage down to loop_robust_scale (n + 1 solves; 0: one).
  int loop_robust_stages = 3;
  double odometry_min_rotation_sigma_rad = 1e-3;  ///< floor of odometry edge std
  double odometry_min_translation_sigma_m = 1e-2;
  /// Drift the odometry edges allow per metre travelled (added to the filter's covariance).
  double odometry_drift_per_m = 0.01;
  double gravity_prior_sigma_rad = 0.01;  ///< std of roll/pitch of each node (<= 0: no prior)
  double gps_robust_scale = 3.0;          ///< Huber scale of GPS residuals (whitened)

  template <class V>
  void visit(V& v) {
    v("max_iterations", max_iterations, "", "Ceres iterations per optimisation");
    v("loop_robust_scale", loop_robust_scale, "", "Cauchy scale of loop edges (whitened units)");
    v("loop_robust_stages", loop_robust_stages, "",
      "graduated loss: first solve with the loop scale 4^n larger, then shrink (0: off)");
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
  bool usable = false;               ///< Ceres' IsSolutionUsable (also true after max_iterations)
  std::size_t gps_factors_used = 0;  ///< GPS factors in the problem (need T_map_enu)
};

/// Closed-form T_map_enu (yaw about z + translation) minimising sum |T * p_enu - p_map|^2 over
/// matched positions (e.g. antenna positions of nodes and their fixes). Returns false when
/// there are fewer than 2 pairs or the horizontal spread is below min_spread_m (yaw unknown).
bool estimateMapFromEnu(const std::vector<Eigen::Vector3d>& p_map,
                        const std::vector<Eigen::Vector3d>& p_enu, Eigen::Isometry3d* T_map_enu,
                        double min_spread_m = 1.0);

class PoseGraph {
 public:
  explicit PoseGraph(PoseGraphConfig config);
  ~PoseGraph();
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;
  PoseGraph(PoseGraph&&) noexcept;
  PoseGraph& operator=(PoseGraph&&) noexcept;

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
  /// Initial T_map_enu (yaw about z + translation; a tilt is dropped). GPS factors added
  /// before it wait and enter the problem when it is set; later calls only reset the value.
  void setMapFromEnu(const Eigen::Isometry3d& T_map_enu);
  bool hasMapFromEnu() const;

  /// Solves in place, warm-started from the current estimates (later calls refine). With loop
  /// edges: loop_robust_stages + 1 solves (iterations and solve_ms are their sums);
  /// initial_cost and final_cost are under the configured losses.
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
