// Synthetic graphs for the pose-graph tests: trajectories with known poses, drifted odometry,
// pose errors. Header-only, test use.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "pointwise_lio/backend/pose_graph.hpp"

namespace pointwise_lio::backend::test {

using Poses = std::vector<Eigen::Isometry3d>;

inline Eigen::Isometry3d makePose(const Eigen::Vector3d& rotation_vector,
                                  const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double angle = rotation_vector.norm();
  if (angle > 0.0) T.linear() = Eigen::AngleAxisd(angle, rotation_vector / angle).matrix();
  T.translation() = t;
  return T;
}

/// Angle (rad) of the rotation between two poses.
inline double rotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

inline double positionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

/// Roll/pitch error (rad): the angle between the up direction seen in the estimated pose,
/// R^T z, and the one seen in the true pose.
inline double tiltError(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_est = estimate.rotation().transpose() * z;
  const Eigen::Vector3d up_true = truth.rotation().transpose() * z;
  return std::acos(std::min(1.0, up_est.dot(up_true)));
}

inline Matrix6d diagonalInformation(double sigma_rotation_rad, double sigma_translation_m) {
  Matrix6d info = Matrix6d::Zero();
  info.diagonal() << Eigen::Vector3d::Constant(1.0 / (sigma_rotation_rad * sigma_rotation_rad)),
      Eigen::Vector3d::Constant(1.0 / (sigma_translation_m * sigma_translation_m));
  return info;
}

/// n poses on a horizontal circle of the given radius (centre (0, radius)), x axis along the
/// direction of travel, starting at the origin: a closed loop of length 2 pi radius.
inline Poses circle(int n, double radius) {
  Poses poses;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    poses.push_back(makePose(Eigen::Vector3d(0, 0, a),
                             Eigen::Vector3d(radius * std::sin(a), radius * (1 - std::cos(a)), 0)));
  }
  return poses;
}

inline Eigen::Isometry3d relative(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return a.inverse() * b;
}

/// Odometry with systematic drift: each relative pose gets its translation scaled and a
/// rotation error (rotation vector, in the later frame) appended.
inline Eigen::Isometry3d drifted(const Eigen::Isometry3d& T_i_j, const Eigen::Vector3d& rot_drift,
                                 double scale) {
  Eigen::Isometry3d T = T_i_j;
  T.translation() *= scale;
  return T * makePose(rot_drift, Eigen::Vector3d::Zero());
}

/// Dead reckoning: the poses that chain the relative poses from `start`.
inline Poses chain(const Eigen::Isometry3d& start, const Poses& relatives) {
  Poses poses{start};
  for (const Eigen::Isometry3d& T : relatives) poses.push_back(poses.back() * T);
  return poses;
}

inline double rmsPositionError(const Poses& estimate, const Poses& truth) {
  double sum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    sum += std::pow(positionError(estimate[k], truth[k]), 2);
  }
  return std::sqrt(sum / truth.size());
}

inline Poses graphPoses(const PoseGraph& graph, int n) {
  Poses poses;
  for (int k = 0; k < n; ++k) poses.push_back(graph.pose(k));
  return poses;
}

}  // namespace pointwise_lio::backend::test
