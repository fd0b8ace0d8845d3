// The fusion steps of the Pipeline: IMU sample, LiDAR point groups, scan completion, map window.
#include <Eigen/Geometry>
#include <cmath>

#include "pipeline_impl.hpp"

namespace pointwise_lio::core {

void Pipeline::Impl::processImu(const ImuSample& sample, ProcessOutput& out) {
  if (!initializer.initialized()) {
    filter_time = std::max(filter_time, sample.t);
    if (!initializer.addSample(sample)) return;
    startFilter();
  } else {
    // Propagate to the sample's time, then fuse its unsaturated channels.
    filter.propagate(sample.t - filter_time, noise);
    filter_time = std::max(filter_time, sample.t);
    const Eigen::Vector3d accel = sample.accel_imu * initializer.status().accel_scale;
    learnImuNoise(ImuSample{sample.t, sample.gyro_imu, accel});
    const ImuUpdateResult r = filter.updateImu(sample.gyro_imu, accel, imu_model);
    boostSaturatedAxes(r);
    followImuOnly(sample, accel);
    ++totals.imu_samples;
    totals.saturated_gyro += static_cast<std::size_t>(r.gyro_saturated);
    totals.saturated_accel += static_cast<std::size_t>(r.accel_saturated);
    updateImuRate(sample.t);
    if (!stateHealthy() && reset_requested) return;
  }
  emitOdometry(out);
}

// Until the next sample, an axis that is saturated now may change faster than the model says.
void Pipeline::Impl::boostSaturatedAxes(const ImuUpdateResult& r) {
  const double boost = config.filter.saturated_process_noise_scale;
  for (int axis = 0; axis < 3; ++axis) {
    noise.omega_scale[axis] = (r.gyro_saturated_axes >> axis) & 1u ? boost : 1.0;
    noise.acc_scale[axis] = (r.accel_saturated_axes >> axis) & 1u ? boost : 1.0;
  }
}

void Pipeline::Impl::learnImuNoise(const ImuSample& s) {
  unsigned gyro_clipped = 0, accel_clipped = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const unsigned bit = 1u << axis;
    if (imu_model.gyro_limit > 0.0 && std::abs(s.gyro_imu[axis]) >= imu_model.gyro_limit) {
      gyro_clipped |= bit;
    }
    if (imu_model.accel_limit > 0.0 && std::abs(s.accel_imu[axis]) >= imu_model.accel_limit) {
      accel_clipped |= bit;
    }
  }
  noise_estimator.add(s, gyro_clipped, accel_clipped);
  if (!config.imu.estimate_noise) return;
  imu_model.gyro_noise = noise_estimator.noise().gyro;
  imu_model.accel_noise = noise_estimator.noise().accel;
}

void Pipeline::Impl::processPointRun(PendingScan& scan, double t_end, ProcessOutput& out) {
  const double cpu_start = threadCpuMs();
  if (!scan.started) {
    scan.started = true;
    scan.at_start = totals;
    scan.divergences_at_start = health.divergences;
  }
  while (!scan.done() && scan.nextTime() <= t_end && !reset_requested) fusePointGroup(scan, out);
  scan.report.cpu_ms += threadCpuMs() - cpu_start;
  if (scan.done()) finishScan(scan, out);
}

void Pipeline::Impl::fusePointGroup(PendingScan& scan, ProcessOutput& out) {
  const double t = scan.nextTime();
  ScanReport& r = scan.report;
  if (!initializer.initialized()) {
    while (!scan.done() && scan.points[scan.next].t == t) {
      ++r.points_before_init;
      ++scan.next;
    }
    return;
  }
  // Propagate to the group's time; points sharing it are fused one after the other.
  if (t > filter_time) {
    filter.propagate(t - filter_time, noise);
    filter_time = t;
  }
  Eigen::Vector3d p_world;
  const std::size_t mapped_before = scan.map_points.size(), world_before = r.points_world.size();
  const auto sample_every = static_cast<std::size_t>(config.health.residual_sample_every);
  while (!scan.done() && scan.points[scan.next].t == t) {
    const Eigen::Vector3d p_lidar = scan.points[scan.next].p_lidar.cast<double>();
    ++scan.next;
    PointOutcome outcome;
    if (++residual_counter % sample_every == 0) {  // health: residual before the update
      const State before = filter.state();
      outcome = fusePoint(filter, map, extrinsic, point_config, p_lidar, knn_scratch, p_world);
      if (outcome != PointOutcome::kNoPlane) sampleResidual(scan, before, p_lidar);
    } else {
      outcome = fusePoint(filter, map, extrinsic, point_config, p_lidar, knn_scratch, p_world);
    }
    if (outcome == PointOutcome::kRejected) {
      ++r.points_rejected;
      continue;
    }
    if (outcome == PointOutcome::kFused) {
      ++r.points_fused;
      ++points_since_odometry;
    } else {
      ++r.points_mapped_only;
    }
    r.points_world.push_back(p_world.cast<float>());
    if (!voxelAlreadyCovered(r.points_world.back(), knn_scratch, config.map.tree.voxel_size_m)) {
      scan.map_points.push_back(r.points_world.back());
    }
  }
  if (!stateHealthy()) {  // restored (or a reset requested): the group is not mapped
    scan.map_points.resize(mapped_before);
    r.points_world.resize(world_before);
    return;
  }
  const int every = config.odometry_every_n_points;
  if (every > 0 && points_since_odometry >= static_cast<std::size_t>(every)) {
    points_since_odometry = 0;
    emitOdometry(out);
  }
}

void Pipeline::Impl::finishScan(PendingScan& scan, ProcessOutput& out) {
  const double cpu_start = threadCpuMs();
  ScanReport& r = scan.report;
  // A diverged scan's points would corrupt the map: they are not inserted, nor are those of
  // the first healthy scan after a restore (it still pulls the restored state in).
  const bool was_on_probation = probation;
  if (checkScanHealth(scan) == HealthFault::kNone) {
    if (!was_on_probation) map.insert(scan.map_points);
    probation = false;
  }
  if (initializer.initialized() && !reset_requested) moveMapWindow();
  r.imu_samples = totals.imu_samples - scan.at_start.imu_samples;
  r.saturated_gyro_channels = totals.saturated_gyro - scan.at_start.saturated_gyro;
  r.saturated_accel_channels = totals.saturated_accel - scan.at_start.saturated_accel;
  r.map_size = map.size();
  checkBootstrap(r);
  scan.map_points.clear();
  scan.map_points.shrink_to_fit();
  r.cpu_ms += threadCpuMs() - cpu_start;
  out.scans.push_back(std::move(r));
}

void Pipeline::Impl::moveMapWindow() {
  const Eigen::Vector3f p = filter.state().p_world_imu.cast<float>();
  const float half = static_cast<float>(0.5 * config.map.window_size_m);
  const float margin = static_cast<float>(config.map.window_move_threshold_m);
  if (map_window_set) {
    const bool near_face = ((p - map_window.min).array() < margin).any() ||
                           ((map_window.max - p).array() < margin).any();
    if (!near_face) return;
  }
  map_window.min = p.array() - half;
  map_window.max = p.array() + half;
  map_window_set = true;
  map.deleteOutside(map_window);
}

Odometry Pipeline::Impl::odometry(double t) const {
  const State& x = filter.state();
  const StateCovariance& P = filter.covariance();
  Odometry o;
  o.t = t;
  o.q_world_imu = Eigen::Quaterniond(x.R_world_imu).normalized();
  o.p_world_imu = x.p_world_imu;
  o.v_world = x.v_world;
  o.omega_imu = x.omega_imu;
  o.acc_imu = x.acc_imu;
  // The filter's rotation error is in the IMU frame; report it in the world frame.
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  J.topLeftCorner<3, 3>() = x.R_world_imu;
  o.pose_covariance = J * P.topLeftCorner<6, 6>() * J.transpose();
  o.twist_covariance.topLeftCorner<3, 3>() = P.block<3, 3>(idx::kVel, idx::kVel);
  o.twist_covariance.topRightCorner<3, 3>() = P.block<3, 3>(idx::kVel, idx::kOmega);
  o.twist_covariance.bottomLeftCorner<3, 3>() = P.block<3, 3>(idx::kOmega, idx::kVel);
  o.twist_covariance.bottomRightCorner<3, 3>() = P.block<3, 3>(idx::kOmega, idx::kOmega);
  return o;
}

}  // namespace pointwise_lio::core
