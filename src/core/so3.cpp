#include "pointwise_lio/core/so3.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace pointwise_lio::core::so3 {
namespace {
constexpr double kSmallAngle = 1e-6;  // rad; below it the Taylor series are used
}  // namespace

Eigen::Matrix3d hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = hat(phi);
  if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() + W + 0.5 * W * W;
  const double a = std::sin(theta) / theta;
  const double b = (1.0 - std::cos(theta)) / (theta * theta);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  // The quaternion route is accurate near 0 and near pi alike.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < kSmallAngle) return 2.0 * v / q.w();
  const double theta = 2.0 * std::atan2(s, q.w());
  return theta * v / s;
}

Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& phi) {
  // Jr(phi) = I - (1 - cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2
  const double theta = phi.norm();
  const Eigen::Matrix3d W = hat(phi);
  if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 6.0;
  const double t2 = theta * theta;
  const double a = (1.0 - std::cos(theta)) / t2;
  const double b = (theta - std::sin(theta)) / (t2 * theta);
  return Eigen::Matrix3d::Identity() - a * W + b * W * W;
}

Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& phi) {
  // Jr^-1(phi) = I + 1/2 [phi]x + (1/t^2 - (1 + cos t)/(2 t sin t)) [phi]x^2
  const double theta = phi.norm();
  const Eigen::Matrix3d W = hat(phi);
  if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 12.0;
  const double c = 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() + 0.5 * W + c * W * W;
}

Eigen::Matrix3d normalize(const Eigen::Matrix3d& R) {
  // One Newton step towards the polar factor, R (3 I - R^T R) / 2: exact to first order in the
  // orthogonality error, which a product of exact rotations keeps near machine precision.
  const Eigen::Matrix3d E = R.transpose() * R;
  if ((E - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
    Eigen::Quaterniond q(R);  // far off: project properly
    q.normalize();
    return q.toRotationMatrix();
  }
  return 0.5 * R * (3.0 * Eigen::Matrix3d::Identity() - E);
}

}  // namespace pointwise_lio::core::so3
