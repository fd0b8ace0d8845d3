// Plain types of the back-end (keyframes, loop closures, GPS fixes). ROS-free: Eigen + std.
// Frames: "odom" is the core's world frame (the filter's gravity-aligned frame, REP 105 odom);
// "map" is the back-end's corrected frame; "enu" is the local East-North-Up frame of the GPS
// origin. T_a_b maps points from frame b into frame a. Times are absolute seconds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace pointwise_lio::backend {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// A selected scan with the filter's pose at its end.
struct Keyframe {
  int id = -1;                       ///< 0, 1, 2, ... in creation order
  double t = 0.0;                    ///< s, time of the pose (the scan's last point)
  Eigen::Isometry3d T_odom_imu = Eigen::Isometry3d::Identity();  ///< filter pose
  /// Filter covariance of [rotation error (rad, odom frame), position (m)] at t.
  Matrix6d pose_covariance = Matrix6d::Identity();
  /// The scan's fused and mapped points, voxel-downsampled, in this keyframe's IMU frame.
  std::vector<Eigen::Vector3f> points_imu;
};

/// A verified loop: the pose of keyframe `query_id` in the frame of keyframe `match_id`.
struct LoopClosure {
  int match_id = -1;                 ///< the earlier keyframe
  int query_id = -1;                 ///< the later keyframe
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
  /// Information of the relative pose, [rotation (rad), translation (m)] in the query frame.
  Matrix6d information = Matrix6d::Identity();
  double fitness_rmse_m = 0.0;       ///< point-to-plane RMSE of the inliers after alignment
  double overlap = 0.0;              ///< fraction of query points with an inlier correspondence
  std::string source;                ///< "radius" (position search) or "scan_context"
};

/// One GPS fix converted to the local ENU frame (see geodetic.hpp).
struct GpsFix {
  double t = 0.0;                    ///< s
  Eigen::Vector3d p_enu = Eigen::Vector3d::Zero();   ///< antenna position, m
  Eigen::Matrix3d covariance_enu = Eigen::Matrix3d::Identity();  ///< m^2
};

/// A keyframe pose after optimisation.
struct CorrectedPose {
  int id = -1;
  double t = 0.0;
  Eigen::Isometry3d T_map_imu = Eigen::Isometry3d::Identity();
};

}  // namespace pointwise_lio::backend
