// Keyframe selection: a scan becomes a keyframe when the filter pose has moved or turned far
// enough since the last keyframe. The keyframe keeps the scan's points (voxel-downsampled, in
// its own IMU frame) for loop verification, the descriptor and the global map.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "pointwise_lio/backend/types.hpp"

namespace pointwise_lio::backend {

struct KeyframeConfig {
  double distance_m = 1.0;     ///< new keyframe after this much translation
  double rotation_deg = 15.0;  ///< ... or this much rotation
  double voxel_m = 0.4;        ///< downsampling of the stored points (0: off)
  int max_points = 6000;       ///< stored points per keyframe at most, chosen evenly (0: all)
  int min_points = 100;        ///< a scan with fewer points never becomes a keyframe

  template <class V>
  void visit(V& v) {
    v("distance", distance_m, "m", "translation between keyframes");
    v("rotation", rotation_deg, "deg", "rotation between keyframes");
    v("voxel", voxel_m, "m", "voxel size of the points a keyframe keeps (0: off)");
    v("max_points", max_points, "", "points a keyframe keeps at most (0: all)");
    v("min_points", min_points, "", "fewest points of a scan that can become a keyframe");
  }
  void validate() const;  ///< throws core::ConfigError naming the parameter
};

/// Keeps, per voxel of edge `voxel_m`, the point nearest the voxel centre, in the order of the
/// voxels' first points (deterministic). voxel_m <= 0: a copy of all points.
std::vector<Eigen::Vector3f> voxelDownsamplePoints(const std::vector<Eigen::Vector3f>& points,
                                                   double voxel_m);

/// At most `max_points` (0: all) of `points`, spread evenly over their order.
std::vector<Eigen::Vector3f> evenSubsetPoints(std::vector<Eigen::Vector3f> points,
                                              std::size_t max_points);

class KeyframeSelector {
 public:
  explicit KeyframeSelector(KeyframeConfig config);

  /// Returns a keyframe (with the next id) when the pose T_odom_imu at time t is far enough
  /// from the last keyframe's (the first call always makes one, given enough points).
  /// `points_odom` are the scan's points in the odom frame (core::ScanReport::points_world).
  std::optional<Keyframe> consider(double t, const Eigen::Isometry3d& T_odom_imu,
                                   const Matrix6d& pose_covariance,
                                   const std::vector<Eigen::Vector3f>& points_odom);
  void reset();
  const KeyframeConfig& config() const { return config_; }

 private:
  KeyframeConfig config_;
  int next_id_ = 0;
  std::optional<Eigen::Isometry3d> last_T_odom_imu_;
};

}  // namespace pointwise_lio::backend
