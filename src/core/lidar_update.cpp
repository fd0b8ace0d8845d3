#include "pointwise_lio/core/lidar_update.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "pointwise_lio/core/so3.hpp"

namespace pointwise_lio::core {

NeighborSpread neighborSpread(const std::vector<Neighbor>& neighbors) {
  NeighborSpread spread;
  for (const Neighbor& nb : neighbors) spread.centroid += nb.point.cast<double>();
  spread.centroid /= static_cast<double>(neighbors.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Neighbor& nb : neighbors) {
    const Eigen::Vector3d q = nb.point.cast<double>() - spread.centroid;
    scatter.noalias() += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter);
  spread.eigenvalues = eig.eigenvalues();
  spread.eigenvectors = eig.eigenvectors();
  return spread;
}

bool fitPlane(const std::vector<Neighbor>& neighbors, std::size_t min_points, double threshold_m,
              Plane& plane) {
  const std::size_t n = neighbors.size();
  if (n < min_points || n < 3) return false;
  const NeighborSpread spread = neighborSpread(neighbors);
  const Eigen::Vector3d& centroid = spread.centroid;
  const Eigen::Vector3d& lambda = spread.eigenvalues;  // ascending
  // Nearly collinear neighbours (one scan ring) leave the normal's roll about the line
  // undetermined: the spread along the second axis must be well above both the spread off the
  // plane and the planarity threshold.
  const double second_axis_std = std::sqrt(std::max(0.0, lambda[1]) / static_cast<double>(n));
  if (!(second_axis_std > 0.5 * threshold_m) || !(lambda[1] > 9.0 * lambda[0])) return false;
  plane.normal = spread.eigenvectors.col(0).normalized();
  plane.d = -plane.normal.dot(centroid);
  plane.rms = std::sqrt(std::max(0.0, lambda[0]) / static_cast<double>(n));
  for (const Neighbor& nb : neighbors) {
    if (std::abs(plane.normal.dot(nb.point.cast<double>()) + plane.d) > threshold_m) return false;
  }
  return true;
}

namespace {

// Velocity of the point p_imu (IMU frame) in the world: v + R (omega x p_imu).
Eigen::Vector3d pointVelocity(const State& x, const Eigen::Vector3d& p_imu) {
  return x.v_world + x.R_world_imu * x.omega_imu.cross(p_imu);
}

}  // namespace

Eigen::Vector3d pointToWorld(const State& x, const Extrinsic& extrinsic,
                             const Eigen::Vector3d& p_lidar) {
  const Eigen::Vector3d p_imu = extrinsic.R_imu_lidar * p_lidar + extrinsic.p_imu_lidar;
  const Eigen::Vector3d p_world = x.R_world_imu * p_imu + x.p_world_imu;
  if (extrinsic.time_offset_s == 0.0) return p_world;
  // Measured dt later than the state's time: first order in dt (|dt| of a few ms).
  return p_world + extrinsic.time_offset_s * pointVelocity(x, p_imu);
}

PointResidual pointToPlane(const State& x, const Extrinsic& extrinsic,
                           const Eigen::Vector3d& p_lidar, const Plane& plane) {
  // r = n^T (R Exp(dtheta) p_imu + p + dp) + d;  dr/ddtheta = -n^T R [p_imu]x = (p_imu x R^T n)^T
  // (The time-offset term of pointToWorld is left out of h: it is dt-small.)
  const Eigen::Vector3d p_imu = extrinsic.R_imu_lidar * p_lidar + extrinsic.p_imu_lidar;
  PointResidual out;
  out.residual = plane.normal.dot(pointToWorld(x, extrinsic, p_lidar)) + plane.d;
  out.h.head<3>() = p_imu.cross(x.R_world_imu.transpose() * plane.normal);
  out.h.tail<3>() = plane.normal;
  return out;
}

ExtrinsicVector extrinsicJacobian(const State& x, const Extrinsic& extrinsic,
                                  const Eigen::Vector3d& p_lidar, const Plane& plane) {
  // p_imu = R_il Exp(dtheta_e) p_lidar + p_il + dp_e  =>  dp_imu = -R_il [p_lidar]x dtheta_e + dp_e
  // r = n^T (R p_imu + p) + d  =>  dr/ddtheta_e = (p_lidar x R_il^T R^T n)^T, dr/ddp_e = (R^T n)^T
  // r = n^T (p_world + dt (v + R (omega x p_imu))) + d  =>  dr/ddt = n^T (v + R (omega x p_imu))
  // (the time-offset term's own dependence on the extrinsic is dt-small and left out)
  const Eigen::Vector3d n_imu = x.R_world_imu.transpose() * plane.normal;
  const Eigen::Vector3d p_imu = extrinsic.R_imu_lidar * p_lidar + extrinsic.p_imu_lidar;
  ExtrinsicVector h;
  h.head<3>() = p_lidar.cross(extrinsic.R_imu_lidar.transpose() * n_imu);
  h.segment<3>(3) = n_imu;
  h[6] = plane.normal.dot(pointVelocity(x, p_imu));
  return h;
}

namespace {

// Innovation gate and update for a point residual that also depends on the estimated extrinsic.
PointOutcome fuseWithExtrinsic(PointwiseEkf& filter, const PointResidual& res,
                               const Eigen::Vector3d& p_lidar, const Plane& plane, double variance,
                               double gate) {
  PoseExtrinsicJacobian h;
  h << res.h, extrinsicJacobian(filter.state(), filter.extrinsic(), p_lidar, plane);
  const double s = filter.poseExtrinsicInnovationVariance(h, variance);
  if (res.residual * res.residual > gate * gate * s) return PointOutcome::kRejected;
  filter.updatePoseExtrinsicScalar(h, res.residual, variance);
  return PointOutcome::kFused;
}

}  // namespace

PointOutcome fusePoint(PointwiseEkf& filter, const IkdTree& map, const Extrinsic& fixed_extrinsic,
                       const PointUpdateConfig& config, const Eigen::Vector3d& p_lidar,
                       std::vector<Neighbor>& scratch, Eigen::Vector3d& p_world) {
  const bool estimated = filter.estimatesExtrinsic();
  const Extrinsic& extrinsic = extrinsicInUse(filter, fixed_extrinsic);
  p_world = pointToWorld(filter.state(), extrinsic, p_lidar);
  map.knn(p_world.cast<float>(), config.knn, static_cast<float>(config.max_neighbor_distance_m),
          scratch);
  Plane plane;
  if (!fitPlane(scratch, static_cast<std::size_t>(config.knn), config.plane_threshold_m, plane)) {
    return PointOutcome::kNoPlane;
  }
  const PointResidual res = pointToPlane(filter.state(), extrinsic, p_lidar, plane);
  if (std::abs(res.residual) > config.max_residual_m) return PointOutcome::kRejected;
  const double variance = config.point_noise_m * config.point_noise_m + plane.rms * plane.rms;
  const double gate = config.residual_gate_sigma;
  if (estimated) {
    const PointOutcome outcome = fuseWithExtrinsic(filter, res, p_lidar, plane, variance, gate);
    if (outcome == PointOutcome::kFused) p_world = pointToWorld(filter.state(), extrinsic, p_lidar);
    return outcome;
  }
  if (res.residual * res.residual > gate * gate * filter.poseInnovationVariance(res.h, variance)) {
    return PointOutcome::kRejected;
  }
  filter.updatePoseScalar(res.h, res.residual, variance);
  p_world = pointToWorld(filter.state(), extrinsic, p_lidar);
  return PointOutcome::kFused;
}

bool voxelAlreadyCovered(const Eigen::Vector3f& p, const std::vector<Neighbor>& neighbors,
                         double voxel_m) {
  if (voxel_m <= 0.0 || neighbors.empty()) return false;
  const float voxel = static_cast<float>(voxel_m);
  const Eigen::Vector3f cell = (p / voxel).array().floor();
  const Eigen::Vector3f centre = (cell.array() + 0.5f) * voxel;
  const float own = (p - centre).squaredNorm();
  for (const Neighbor& nb : neighbors) {
    const Eigen::Vector3f nb_cell = (nb.point / voxel).array().floor();
    if (nb_cell == cell && (nb.point - centre).squaredNorm() <= own) return true;
  }
  return false;
}

}  // namespace pointwise_lio::core
