// Private pieces of the Backend: the odometry buffer, the work items of the background thread
// and the small pieces of math (odometry edge information, GPS covariance, ENU alignment).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <variant>
#include <vector>

#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/backend/types.hpp"
#include "pointwise_lio/core/pipeline.hpp"

namespace pointwise_lio::backend::detail {

/// The filter pose at one instant (what the back-end needs of core::Odometry).
struct PoseSample {
  double t = 0.0;
  Eigen::Isometry3d T_odom_imu = Eigen::Isometry3d::Identity();
  Matrix6d pose_covariance = Matrix6d::Identity();
};

/// The last `span_s` seconds of odometry, for the pose at a scan's end or a GPS fix time.
class OdometryBuffer {
 public:
  explicit OdometryBuffer(double span_s) : span_s_(span_s) {}

  /// Appends (samples not newer than the latest are ignored) and drops the too old.
  void add(const core::Odometry& odometry);
  /// The pose at t, interpolated between the samples around it (slerp / linear; covariance of
  /// the nearer one). nullopt when no sample lies within max_gap_s of t, or t is older than the
  /// buffer; a t up to max_gap_s past the newest sample gets the newest pose.
  std::optional<PoseSample> at(double t, double max_gap_s) const;
  bool empty() const { return samples_.empty(); }
  double oldest() const { return samples_.front().t; }
  double newest() const { return samples_.back().t; }
  void clear() { samples_.clear(); }

 private:
  double span_s_;
  std::deque<PoseSample> samples_;
};

/// A new keyframe for the graph.
struct KeyframeJob {
  Keyframe keyframe;
};

/// A GPS fix (covariance already checked and floored) with the odometry pose at its time.
struct GpsJob {
  GpsFix fix;
  Eigen::Isometry3d T_odom_imu = Eigen::Isometry3d::Identity();
};

using Job = std::variant<KeyframeJob, GpsJob>;

/// A fix tied to a graph node, kept until T_map_enu is initialised.
struct TiedFix {
  int node_id = -1;
  Eigen::Vector3d p_node_antenna = Eigen::Vector3d::Zero();
  GpsFix fix;
};

/// Information of the odometry edge from keyframe `from` to `to` (see docs/BACKEND.md): the
/// growth of the filter's covariance between them, rotated into `to`'s frame and clamped to be
/// positive semi-definite, plus the floors and a drift per metre travelled.
Matrix6d odometryEdgeInformation(const Keyframe& from, const Keyframe& to,
                                 const PoseGraphConfig& graph, double rotation_drift_per_m);

/// Horizontal std of a fix: the root of the larger eigenvalue of its east/north block.
double horizontalSigma(const Eigen::Matrix3d& covariance_enu);

/// The covariance a fix is used with: default_sigma when it has none (zero, non-finite or not
/// positive semi-definite), then its eigenvalues floored at min_sigma^2.
Eigen::Matrix3d usableGpsCovariance(const Eigen::Matrix3d& covariance_enu, const GpsConfig& gps);

/// Least-squares yaw + translation T_map_enu with p_map ~ T_map_enu * p_enu: a 2-D Procrustes
/// fit of the horizontal positions, the height from the mean difference. Needs >= 2 pairs.
Eigen::Isometry3d fitMapFromEnu(const std::vector<Eigen::Vector3d>& p_enu,
                                const std::vector<Eigen::Vector3d>& p_map);

/// Largest horizontal distance of a fix from the first one (m).
double horizontalSpan(const std::vector<TiedFix>& fixes);

}  // namespace pointwise_lio::backend::detail
