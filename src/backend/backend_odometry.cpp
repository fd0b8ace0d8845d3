// The back-end's odometry buffer: poses at scan ends and GPS fix times.
#include <algorithm>

#include "backend_internal.hpp"

namespace pointwise_lio::backend::detail {

void OdometryBuffer::add(const core::Odometry& odometry) {
  if (!samples_.empty() && odometry.t <= samples_.back().t) return;
  if (!odometry.q_world_imu.coeffs().allFinite() || !odometry.p_world_imu.allFinite()) return;
  PoseSample s;
  s.t = odometry.t;
  s.T_odom_imu.linear() = odometry.q_world_imu.normalized().toRotationMatrix();
  s.T_odom_imu.translation() = odometry.p_world_imu;
  s.pose_covariance = odometry.pose_covariance;
  samples_.push_back(s);
  while (samples_.size() > 2 && samples_.front().t < odometry.t - span_s_) samples_.pop_front();
}

std::optional<PoseSample> OdometryBuffer::at(double t, double max_gap_s) const {
  if (samples_.empty() || t < samples_.front().t - max_gap_s) return std::nullopt;
  if (t >= samples_.back().t) {
    if (t - samples_.back().t > max_gap_s) return std::nullopt;
    PoseSample s = samples_.back();
    s.t = t;
    return s;
  }
  if (t <= samples_.front().t) {
    PoseSample s = samples_.front();
    s.t = t;
    return s;
  }
  // First sample newer than t; the one before it is at or before t.
  const auto b = std::upper_bound(samples_.begin(), samples_.end(), t,
                                  [](double v, const PoseSample& s) { return v < s.t; });
  const auto a = b - 1;
  if (std::min(t - a->t, b->t - t) > max_gap_s) return std::nullopt;
  const double u = (t - a->t) / (b->t - a->t);
  const Eigen::Quaterniond qa(a->T_odom_imu.linear()), qb(b->T_odom_imu.linear());
  PoseSample s;
  s.t = t;
  s.T_odom_imu.linear() = qa.slerp(u, qb).toRotationMatrix();
  s.T_odom_imu.translation() =
      (1.0 - u) * a->T_odom_imu.translation() + u * b->T_odom_imu.translation();
  s.pose_covariance = u < 0.5 ? a->pose_covariance : b->pose_covariance;
  return s;
}

}  // namespace pointwise_lio::backend::detail
