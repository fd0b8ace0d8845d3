// The Backend's getters: copies of the graph side's results taken under state_mutex, so they
// are safe to call from any thread while the background thread works.
#include <algorithm>

#include "backend_impl.hpp"

namespace pointwise_lio::backend {

Eigen::Isometry3d Backend::T_map_odom() const {
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  return impl_->T_map_odom;
}

Eigen::Isometry3d Backend::correct(double t, const Eigen::Isometry3d& T_odom_imu) const {
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  const std::vector<Keyframe>& kfs = impl_->keyframes;
  if (kfs.empty()) return impl_->T_map_odom * T_odom_imu;
  // The keyframe at or before t (the first one for earlier times).
  auto after = std::upper_bound(kfs.begin(), kfs.end(), t,
                                [](double v, const Keyframe& kf) { return v < kf.t; });
  const std::size_t k =
      after == kfs.begin() ? 0 : static_cast<std::size_t>(after - kfs.begin()) - 1;
  const Eigen::Isometry3d T_map_odom_k = impl_->T_map_imu[k] * kfs[k].T_odom_imu.inverse();
  return T_map_odom_k * T_odom_imu;
}

std::vector<CorrectedPose> Backend::keyframePoses() const {
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  std::vector<CorrectedPose> poses;
  poses.reserve(impl_->keyframes.size());
  for (std::size_t i = 0; i < impl_->keyframes.size(); ++i) {
    poses.push_back({impl_->keyframes[i].id, impl_->keyframes[i].t, impl_->T_map_imu[i]});
  }
  return poses;
}

std::vector<LoopClosure> Backend::loops() const {
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  return impl_->loops;
}

std::vector<Eigen::Vector3f> Backend::globalMap() const {
  std::vector<Eigen::Vector3f> points;
  {
    std::lock_guard<std::mutex> lock(impl_->state_mutex);
    for (std::size_t i = 0; i < impl_->keyframes.size(); ++i) {
      const Eigen::Isometry3f T = impl_->T_map_imu[i].cast<float>();
      // Each keyframe thinned on its own first, so the copy stays near the map's size.
      for (const Eigen::Vector3f& p : impl_->keyframes[i].points_imu) points.push_back(T * p);
    }
  }
  return voxelDownsamplePoints(points, impl_->config.global_map_voxel_m);
}

bool Backend::mapFromEnu(Eigen::Isometry3d* T_map_enu) const {
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  if (!impl_->stats.gps_aligned) return false;
  if (T_map_enu) *T_map_enu = impl_->T_map_enu;
  return true;
}

BackendStats Backend::stats() const {
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  return impl_->stats;
}

}  // namespace pointwise_lio::backend
