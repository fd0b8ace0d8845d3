// The back-end's small pieces of math: odometry edge information, GPS covariance, ENU fit.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "backend_internal.hpp"

namespace pointwise_lio::backend::detail {
namespace {

/// The symmetric part of M with its negative eigenvalues set to zero.
template <int N>
Eigen::Matrix<double, N, N> clampPsd(const Eigen::Matrix<double, N, N>& M) {
  const Eigen::Matrix<double, N, N> S = 0.5 * (M + M.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(S);
  const Eigen::Matrix<double, N, 1> lambda = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

Matrix6d odometryEdgeInformation(const Keyframe& from, const Keyframe& to,
                                 const PoseGraphConfig& graph, double rotation_drift_per_m) {
  // The filter's covariance is absolute (odom frame) and, while the LiDAR sees its local map,
  // bounded: its growth between two keyframes is the part of the relative motion's uncertainty
  // the filter knows about (zero or negative when the map holds it). Rotate the growth from the
  // odom frame into `to`'s IMU frame, where the graph measures the edge error.
  Matrix6d growth = to.pose_covariance - from.pose_covariance;
  if (!growth.allFinite()) growth.setZero();
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R_imu_odom = to.T_odom_imu.linear().transpose();
  A.topLeftCorner<3, 3>() = R_imu_odom;
  A.bottomRightCorner<3, 3>() = R_imu_odom;
  Matrix6d covariance = clampPsd<6>(A * growth * A.transpose());
  // The drift the filter does not see (map errors, correlated point noise), growing with the
  // distance travelled, and floors so that no edge is arbitrarily stiff.
  const double d = (from.T_odom_imu.inverse() * to.T_odom_imu).translation().norm();
  const double var_rotation =
      std::pow(graph.odometry_min_rotation_sigma_rad, 2) + std::pow(rotation_drift_per_m * d, 2);
  const double var_translation = std::pow(graph.odometry_min_translation_sigma_m, 2) +
                                 std::pow(graph.odometry_drift_per_m * d, 2);
  covariance.topLeftCorner<3, 3>().diagonal().array() += var_rotation;
  covariance.bottomRightCorner<3, 3>().diagonal().array() += var_translation;
  Matrix6d information = covariance.ldlt().solve(Matrix6d::Identity());
  return 0.5 * (information + information.transpose());
}

double horizontalSigma(const Eigen::Matrix3d& covariance_enu) {
  const Eigen::Matrix2d H = covariance_enu.topLeftCorner<2, 2>();
  if (!H.allFinite()) return INFINITY;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (H + H.transpose()));
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

Eigen::Matrix3d usableGpsCovariance(const Eigen::Matrix3d& covariance_enu, const GpsConfig& gps) {
  Eigen::Matrix3d C = 0.5 * (covariance_enu + covariance_enu.transpose());
  bool unknown = !C.allFinite() || C.trace() <= 0.0;
  if (!unknown) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    unknown = eig.eigenvalues().minCoeff() < 0.0;
  }
  if (unknown) C = Eigen::Matrix3d::Identity() * gps.default_sigma_m * gps.default_sigma_m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(gps.min_sigma_m * gps.min_sigma_m);
  return eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
}

Eigen::Isometry3d fitMapFromEnu(const std::vector<Eigen::Vector3d>& p_enu,
                                const std::vector<Eigen::Vector3d>& p_map) {
  const std::size_t n = std::min(p_enu.size(), p_map.size());
  Eigen::Vector3d mean_enu = Eigen::Vector3d::Zero(), mean_map = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_enu += p_enu[i] / double(n);
    mean_map += p_map[i] / double(n);
  }
  // 2-D Procrustes: yaw = atan2(sum a x b, sum a . b) over the centred horizontal positions.
  double cross = 0.0, dot = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = (p_enu[i] - mean_enu).head<2>();
    const Eigen::Vector2d b = (p_map[i] - mean_map).head<2>();
    cross += a.x() * b.y() - a.y() * b.x();
    dot += a.dot(b);
  }
  Eigen::Isometry3d T_map_enu = Eigen::Isometry3d::Identity();
  T_map_enu.linear() = Eigen::AngleAxisd(std::atan2(cross, dot), Eigen::Vector3d::UnitZ()).matrix();
  T_map_enu.translation() = mean_map - T_map_enu.linear() * mean_enu;
  return T_map_enu;
}

double horizontalSpan(const std::vector<TiedFix>& fixes) {
  double span = 0.0;
  for (const TiedFix& f : fixes) {
    span = std::max(span, (f.fix.p_enu - fixes.front().fix.p_enu).head<2>().norm());
  }
  return span;
}

}  // namespace pointwise_lio::backend::detail
