// Keyframe selection and the point thinning a keyframe applies to its scan.
#include "pointwise_lio/backend/keyframes.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::backend {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

/// Voxel index packed into 64 bits (21 bits per axis: +-1e6 voxels, 0.4 km at 0.4 mm).
std::uint64_t voxelKey(const Eigen::Vector3f& p, double inv_voxel, Eigen::Vector3d* centre,
                       double voxel_m) {
  const Eigen::Vector3d idx = (p.cast<double>() * inv_voxel).array().floor();
  *centre = (idx.array() + 0.5) * voxel_m;
  auto pack = [](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + (1 << 20)) & 0x1FFFFF;
  };
  return (pack(idx.x()) << 42) | (pack(idx.y()) << 21) | pack(idx.z());
}

}  // namespace

void KeyframeConfig::validate() const {
  using core::requireParam;
  requireParam(std::isfinite(distance_m) && distance_m > 0.0, "backend/keyframe/distance",
               distance_m, "a finite value > 0");
  requireParam(std::isfinite(rotation_deg) && rotation_deg > 0.0 && rotation_deg <= 180.0,
               "backend/keyframe/rotation", rotation_deg, "a value in (0, 180]");
  requireParam(std::isfinite(voxel_m) && voxel_m >= 0.0, "backend/keyframe/voxel", voxel_m,
               "a finite value >= 0");
  requireParam(max_points >= 0, "backend/keyframe/max_points", max_points, "an integer >= 0");
  requireParam(min_points >= 0, "backend/keyframe/min_points", min_points, "an integer >= 0");
  requireParam(max_points == 0 || max_points >= min_points, "backend/keyframe/max_points",
               max_points, "0 or at least backend/keyframe/min_points");
}

std::vector<Eigen::Vector3f> voxelDownsamplePoints(const std::vector<Eigen::Vector3f>& points,
                                                   double voxel_m) {
  if (!(voxel_m > 0.0)) return points;
  const double inv_voxel = 1.0 / voxel_m;
  std::unordered_map<std::uint64_t, std::size_t> slot_of_voxel;
  slot_of_voxel.reserve(points.size());
  std::vector<Eigen::Vector3f> kept;
  std::vector<double> kept_d2;  // squared distance of each kept point to its voxel centre
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    Eigen::Vector3d centre;
    const std::uint64_t key = voxelKey(p, inv_voxel, &centre, voxel_m);
    const double d2 = (p.cast<double>() - centre).squaredNorm();
    auto [it, inserted] = slot_of_voxel.try_emplace(key, kept.size());
    if (inserted) {
      kept.push_back(p);
      kept_d2.push_back(d2);
    } else if (d2 < kept_d2[it->second]) {
      kept[it->second] = p;
      kept_d2[it->second] = d2;
    }
  }
  return kept;
}

std::vector<Eigen::Vector3f> evenSubsetPoints(std::vector<Eigen::Vector3f> points,
                                              std::size_t max_points) {
  if (max_points == 0 || points.size() <= max_points) return points;
  std::vector<Eigen::Vector3f> subset;
  subset.reserve(max_points);
  // Index i * n / m for i = 0..m-1: evenly spread, first point always kept.
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < max_points; ++i) subset.push_back(points[i * n / max_points]);
  return subset;
}

KeyframeSelector::KeyframeSelector(KeyframeConfig config) : config_(std::move(config)) {
  config_.validate();
}

std::optional<Keyframe> KeyframeSelector::consider(
    double t, const Eigen::Isometry3d& T_odom_imu, const Matrix6d& pose_covariance,
    const std::vector<Eigen::Vector3f>& points_odom) {
  if (points_odom.size() < static_cast<std::size_t>(config_.min_points)) return std::nullopt;
  if (last_T_odom_imu_) {
    const Eigen::Isometry3d T_last_now = last_T_odom_imu_->inverse() * T_odom_imu;
    const double moved_m = T_last_now.translation().norm();
    const double turned_rad = Eigen::AngleAxisd(T_last_now.linear()).angle();
    if (moved_m < config_.distance_m && turned_rad < config_.rotation_deg * kDegToRad) {
      return std::nullopt;
    }
  }
  Keyframe kf;
  kf.t = t;
  kf.T_odom_imu = T_odom_imu;
  kf.pose_covariance = pose_covariance;
  // p_imu = T_odom_imu^-1 p_odom, in float after the transform is formed in double.
  const Eigen::Isometry3f T_imu_odom = T_odom_imu.inverse().cast<float>();
  std::vector<Eigen::Vector3f> points_imu;
  points_imu.reserve(points_odom.size());
  for (const Eigen::Vector3f& p : points_odom) points_imu.push_back(T_imu_odom * p);
  points_imu = voxelDownsamplePoints(points_imu, config_.voxel_m);
  kf.points_imu =
      evenSubsetPoints(std::move(points_imu), static_cast<std::size_t>(config_.max_points));
  kf.id = next_id_++;
  last_T_odom_imu_ = T_odom_imu;
  return kf;
}

void KeyframeSelector::reset() {
  next_id_ = 0;
  last_T_odom_imu_.reset();
}

}  // namespace pointwise_lio::backend
