// GPS on the graph side: a fix is tied to the keyframe nearest in time through the odometry
// between them; the fixes wait until they span gps/min_alignment_distance, then T_map_enu is
// fitted (yaw + translation) and all of them become GPS factors; later fixes go in directly,
// with an optimisation at most every gps/min_optimize_interval of fix time.
#include "backend_impl.hpp"

namespace pointwise_lio::backend {

void Backend::Impl::processGps(const detail::GpsJob& job) {
  if (keyframes.empty()) {
    std::lock_guard<std::mutex> lock(state_mutex);
    ++stats.gps_fixes_rejected;
    return;
  }
  const Keyframe& kf = keyframes[nearestKeyframe(job.fix.t)];
  const Eigen::Vector3d lever_arm(config.gps.lever_arm[0], config.gps.lever_arm[1],
                                  config.gps.lever_arm[2]);
  detail::TiedFix tied;
  tied.node_id = kf.id;
  // p_node_antenna = T_odom_kf^-1 * T_odom_imu(t_fix) * lever_arm
  tied.p_node_antenna = kf.T_odom_imu.inverse() * (job.T_odom_imu * lever_arm);
  tied.fix = job.fix;
  {
    std::lock_guard<std::mutex> lock(state_mutex);
    ++stats.gps_fixes_used;
  }
  if (!graph->hasMapFromEnu()) {
    gps_unaligned.push_back(tied);
    if (alignGps()) optimizeAndUpdate(job.fix.t);
    return;
  }
  addGpsFactor(tied);
  if (job.fix.t - last_gps_optimize_t >= config.gps.min_optimize_interval_s) {
    optimizeAndUpdate(job.fix.t);
  }
}

void Backend::Impl::addGpsFactor(const detail::TiedFix& tied) {
  graph->addGps(tied.node_id, tied.p_node_antenna, tied.fix.p_enu, tied.fix.covariance_enu);
  gps_factors_pending = true;
}

/// Once the waiting fixes span the alignment distance: T_map_enu from a 2-D fit of their ENU
/// positions to the antennas' corrected map positions, and all of them into the graph.
bool Backend::Impl::alignGps() {
  if (gps_unaligned.size() < 2 ||
      detail::horizontalSpan(gps_unaligned) < config.gps.min_alignment_distance_m) {
    return false;
  }
  std::vector<Eigen::Vector3d> p_enu, p_map;
  for (const detail::TiedFix& f : gps_unaligned) {
    p_enu.push_back(f.fix.p_enu);
    p_map.push_back(T_map_imu[static_cast<std::size_t>(f.node_id)] * f.p_node_antenna);
  }
  graph->setMapFromEnu(detail::fitMapFromEnu(p_enu, p_map));
  for (const detail::TiedFix& f : gps_unaligned) addGpsFactor(f);
  gps_unaligned.clear();
  std::lock_guard<std::mutex> lock(state_mutex);
  stats.gps_aligned = true;
  return true;
}

}  // namespace pointwise_lio::backend
