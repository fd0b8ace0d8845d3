// LiDAR point update: point to world, k nearest map points, plane fit with a planarity check,
// point-to-plane residual and its Jacobian with respect to [dtheta, dp].
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/ikd_tree.hpp"

namespace pointwise_lio::core {

/// Plane n . x + d = 0 with |n| = 1.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  double rms = 0.0;  ///< rms distance of the neighbours to the plane (m)
};

/// Centroid of the neighbours and the eigen-decomposition of their scatter matrix
/// sum (q - centroid)(q - centroid)^T: eigenvalues ascending (divide by the count for the
/// covariance), eigenvectors the matching columns. Needs at least one neighbour. Shared by
/// fitPlane() and the back-end's ICP plane fit and structure test.
struct NeighborSpread {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();
};
NeighborSpread neighborSpread(const std::vector<Neighbor>& neighbors);

/// Least-squares plane of the neighbours (centroid + smallest principal axis). Fails (returns
/// false) with fewer than `min_points`, when any neighbour is farther than `threshold_m` from
/// the plane, or when the neighbours are (nearly) collinear (second-axis std <= threshold / 2).
bool fitPlane(const std::vector<Neighbor>& neighbors, std::size_t min_points, double threshold_m,
              Plane& plane);

struct PointResidual {
  double residual = 0.0;             ///< n . p_world + d (m)
  Eigen::Matrix<double, 6, 1> h;     ///< d residual / d [dtheta, dp]
};

/// The extrinsic to transform points with: the filter's estimate when it estimates the extrinsic
/// (filter/estimate_extrinsic), else the fixed, configured one.
inline const Extrinsic& extrinsicInUse(const PointwiseEkf& filter, const Extrinsic& fixed) {
  return filter.estimatesExtrinsic() ? filter.extrinsic() : fixed;
}

/// p_world = R_world_imu p_imu + p_world_imu + dt (v_world + R_world_imu (omega_imu x p_imu))
/// with p_imu = R_imu_lidar p_lidar + p_imu_lidar and dt = extrinsic.time_offset_s: the point
/// moved with the sensor for dt beyond the state's time (first order).
Eigen::Vector3d pointToWorld(const State& x, const Extrinsic& extrinsic,
                             const Eigen::Vector3d& p_lidar);
/// Residual and Jacobian: h = [ (p_imu x R^T n)^T, n^T ].
PointResidual pointToPlane(const State& x, const Extrinsic& extrinsic,
                           const Eigen::Vector3d& p_lidar, const Plane& plane);
/// d residual / d [dtheta_e, dp_e, dt] (calibration perturbed as in state.hpp):
/// [ (p_lidar x (R_world_imu R_imu_lidar)^T n)^T, (R_world_imu^T n)^T,
///   n^T (v_world + R_world_imu (omega_imu x p_imu)) ].
ExtrinsicVector extrinsicJacobian(const State& x, const Extrinsic& extrinsic,
                                  const Eigen::Vector3d& p_lidar, const Plane& plane);

struct PointUpdateConfig {
  int knn = 5;
  double max_neighbor_distance_m = 1.5;
  double plane_threshold_m = 0.1;
  double max_residual_m = 0.5;
  double residual_gate_sigma = 4.0;  ///< reject r^2 > gate^2 * innovation variance
  double point_noise_m = 0.2;
};

enum class PointOutcome { kFused, kRejected, kNoPlane };

/// Matches one point against the map and, when a valid plane is found and the residual passes
/// the absolute and the innovation gate, fuses it with variance point_noise^2 + plane rms^2.
/// `p_world` returns the point in the world with the (updated) pose. `extrinsic` is the fixed
/// T_imu_lidar; when the filter estimates the extrinsic, its estimate is used (and updated).
PointOutcome fusePoint(PointwiseEkf& filter, const IkdTree& map, const Extrinsic& extrinsic,
                       const PointUpdateConfig& config, const Eigen::Vector3d& p_lidar,
                       std::vector<Neighbor>& scratch, Eigen::Vector3d& p_world);

/// True when one of the neighbours already lies in the map voxel (edge voxel_m) of p and is at
/// least as near its centre: inserting p would be thinned away anyway, so the caller can skip
/// the insert (the map's own thinning stays the rule; this only saves tree work).
bool voxelAlreadyCovered(const Eigen::Vector3f& p, const std::vector<Neighbor>& neighbors,
                         double voxel_m);

}  // namespace pointwise_lio::core
