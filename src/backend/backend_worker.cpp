// The graph side of the Backend: a new keyframe becomes a node with an odometry edge and a
// gravity prior, gets a loop search, and an accepted loop triggers an optimisation that moves
// every keyframe and the correction T_map_odom.
#include <algorithm>
#include <type_traits>

#include "backend_impl.hpp"

namespace pointwise_lio::backend {

void Backend::Impl::run(detail::Job& job) {
  std::visit(
      [this](auto& j) {
        using T = std::decay_t<decltype(j)>;
        if constexpr (std::is_same_v<T, detail::KeyframeJob>) {
          processKeyframe(std::move(j.keyframe));
        } else {
          processGps(j);
        }
      },
      job);
}

void Backend::Impl::processKeyframe(Keyframe kf) {
  // The node starts where the current correction puts the filter pose; with it the odometry
  // edge to the previous node is satisfied exactly and the graph's cost does not change.
  const Eigen::Isometry3d T_map_kf = T_map_odom * kf.T_odom_imu;
  graph->addNode(kf.id, T_map_kf);
  if (!keyframes.empty()) {
    const Keyframe& prev = keyframes.back();
    graph->addOdometryEdge(prev.id, kf.id, prev.T_odom_imu.inverse() * kf.T_odom_imu,
                           detail::odometryEdgeInformation(prev, kf, config.graph,
                                                           config.odometry_rotation_drift_per_m));
  }
  if (config.graph.gravity_prior_sigma_rad > 0.0) {
    graph->addGravityPrior(kf.id, kf.T_odom_imu.linear().transpose() * Eigen::Vector3d::UnitZ());
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex);
    stats.keyframe_points += kf.points_imu.size();
    keyframes.push_back(std::move(kf));
    T_map_imu.push_back(T_map_kf);
    stats.keyframes = keyframes.size();
  }
  bool optimise = false;
  if (config.loop.enable) {
    detector.addKeyframe(keyframes.back());
    const std::optional<LoopClosure> loop = detector.detect(keyframes, T_map_imu);
    std::lock_guard<std::mutex> lock(state_mutex);
    stats.loop = detector.stats();
    if (loop) {
      graph->addLoopEdge(loop->match_id, loop->query_id, loop->T_match_query, loop->information);
      loops.push_back(*loop);
      stats.loops_accepted = loops.size();
      optimise = true;
    }
  }
  // GPS factors that waited for the rate limit go in with the next keyframe's optimisation.
  optimise = optimise || (gps_factors_pending && keyframes.back().t - last_gps_optimize_t >=
                                                     config.gps.min_optimize_interval_s);
  if (optimise) {
    optimizeAndUpdate(keyframes.back().t);
  } else {
    std::lock_guard<std::mutex> lock(state_mutex);
    updateCorrectionLocked();
  }
}

/// Optimises at data time t_data (for the GPS rate limit) and moves every keyframe.
void Backend::Impl::optimizeAndUpdate(double t_data) {
  const PoseGraphSummary summary = graph->optimize();
  if (gps_factors_pending) {
    gps_factors_pending = false;
    last_gps_optimize_t = t_data;
  }
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(keyframes.size());
  for (const Keyframe& kf : keyframes) poses.push_back(graph->pose(kf.id));
  std::lock_guard<std::mutex> lock(state_mutex);
  ++stats.optimizations;
  stats.last_solve_ms = summary.solve_ms;
  stats.last_solve_iterations = summary.iterations;
  stats.last_solve_converged = summary.converged;
  stats.last_solve_final_cost = summary.final_cost;
  T_map_imu = std::move(poses);
  if (graph->hasMapFromEnu()) T_map_enu = graph->T_map_enu();
  updateCorrectionLocked();
}

/// T_map_odom = T_map_imu(latest) * T_odom_imu(latest)^-1 (state_mutex held).
void Backend::Impl::updateCorrectionLocked() {
  if (keyframes.empty()) return;
  T_map_odom = T_map_imu.back() * keyframes.back().T_odom_imu.inverse();
}

std::size_t Backend::Impl::nearestKeyframe(double t) const {
  const auto after = std::lower_bound(keyframes.begin(), keyframes.end(), t,
                                      [](const Keyframe& kf, double v) { return kf.t < v; });
  if (after == keyframes.begin()) return 0;
  if (after == keyframes.end()) return keyframes.size() - 1;
  const auto before = after - 1;
  return static_cast<std::size_t>((t - before->t <= after->t - t ? before : after) -
                                  keyframes.begin());
}

}  // namespace pointwise_lio::backend
