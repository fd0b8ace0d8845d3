// Private, Ceres-free access to the pose graph's factors for tests: residual and Jacobians
// evaluated by Ceres itself (CostFunction::Evaluate) at given poses. Jacobians are returned both
// in the ambient coordinates (quaternion [x, y, z, w], 4 columns) and in the tangent space of
// the quaternion manifold (3 columns: J_ambient * PlusJacobian of EigenQuaternionManifold, whose
// Plus is q <- [cos|d|, sin|d| d/|d|] * q, i.e. a left rotation by the angle 2|d|).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pointwise_lio/backend/types.hpp"

namespace pointwise_lio::backend::detail {

struct FactorEvaluation {
  Eigen::VectorXd residual;
  std::vector<Eigen::MatrixXd> jacobians_ambient;  ///< one per parameter block
  std::vector<Eigen::MatrixXd> jacobians_tangent;  ///< same, quaternion blocks in 3 columns
};

/// Blocks: q_i, t_i, q_j, t_j.
FactorEvaluation evaluateRelativeFactor(const Eigen::Isometry3d& T_map_i,
                                        const Eigen::Isometry3d& T_map_j,
                                        const Eigen::Isometry3d& T_i_j_meas,
                                        const Matrix6d& information);
/// Blocks: q.
FactorEvaluation evaluateGravityFactor(const Eigen::Isometry3d& T_map_imu,
                                       const Eigen::Vector3d& up_imu, double sigma_rad);
/// Blocks: q, t, [yaw, tx, ty, tz].
FactorEvaluation evaluateGpsFactor(const Eigen::Isometry3d& T_map_imu,
                                   const Eigen::Vector4d& yaw_t_map_enu,
                                   const Eigen::Vector3d& p_node_antenna,
                                   const Eigen::Vector3d& p_enu,
                                   const Eigen::Matrix3d& covariance_enu);

}  // namespace pointwise_lio::backend::detail
