// SO(3) helpers: hat, exponential and logarithm maps, right Jacobian and its inverse.
// Conventions: Exp(phi) = I + sin|phi|/|phi| [phi]x + (1 - cos|phi|)/|phi|^2 [phi]x^2, and the
// right Jacobian satisfies Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d) for small d.
#pragma once

#include <Eigen/Core>

namespace pointwise_lio::core::so3 {

/// Skew-symmetric matrix: hat(a) * b == a.cross(b).
Eigen::Matrix3d hat(const Eigen::Vector3d& a);
/// Rotation matrix of the rotation vector phi (rad).
Eigen::Matrix3d Exp(const Eigen::Vector3d& phi);
/// Rotation vector (rad, |phi| <= pi) of the rotation matrix R.
Eigen::Vector3d Log(const Eigen::Matrix3d& R);
/// Right Jacobian Jr(phi).
Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& phi);
/// Inverse of the right Jacobian, Jr(phi)^-1 (closed form).
Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& phi);
/// Projects a nearly orthonormal matrix back onto SO(3).
Eigen::Matrix3d normalize(const Eigen::Matrix3d& R);

}  // namespace pointwise_lio::core::so3
