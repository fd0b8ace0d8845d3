// Moving-start bootstrap of the Pipeline: initial velocity from the first map match, then a
// replay of all inputs since the start with the corrected velocity (docs/ESTIMATOR.md).
#include <algorithm>
#include <iterator>
#include <limits>

#include "pipeline_impl.hpp"
#include "pointwise_lio/core/stationarity.hpp"

namespace pointwise_lio::core {
namespace {
// The calibration states: the extrinsic and/or the time offset; a part not estimated has a
// prior of zero and no walk, so it stays exactly as configured.
ExtrinsicModel extrinsicModel(const FilterConfig& c) {
  ExtrinsicModel m;
  if (c.estimate_extrinsic) {
    m.rotation_std_rad = c.extrinsic_rotation_std_rad;
    m.translation_std_m = c.extrinsic_translation_std_m;
    m.rotation_walk = c.extrinsic_rotation_walk;
    m.translation_walk = c.extrinsic_translation_walk;
  } else {
    m.rotation_std_rad = m.translation_std_m = 0.0;
  }
  if (c.estimate_time_offset) {
    m.time_offset_std_s = c.time_offset_std_s;
    m.time_offset_walk = c.time_offset_walk;
  }
  return m;
}
}  // namespace

void Pipeline::Impl::startFilter() {
  State x = initializer.state();
  x.v_world = bootstrap.v0_world;
  filter.reset(x, initializer.covariance());
  filter.setCovarianceBatch(config.filter.covariance_batch_s);
  if (config.filter.estimate_extrinsic || config.filter.estimate_time_offset) {
    filter.estimateExtrinsic(extrinsic, extrinsicModel(config.filter));
  }
  filter_time = initializer.time();
  bootstrap.start_time = filter_time;
  if (config.imu.estimate_noise) {
    noise_estimator.seed(initializer.windowNoise());
    imu_model.gyro_noise = noise_estimator.noise().gyro;
    imu_model.accel_noise = noise_estimator.noise().accel;
  }
  // A static-looking start is checked against the first map matches too (a constant velocity
  // is invisible to the IMU), unless it could not become a moving start anyway.
  const bool can_move = config.init.allow_moving_start && config.init.bootstrap_max_replays > 0;
  if (initializer.status().static_start && !can_move) {
    stopRecording();
    return;
  }
  bootstrap.imu_only.reset(x, initializer.covariance());
  bootstrap.imu_only_time = filter_time;
}

void Pipeline::Impl::record(const ImuSample& sample) {
  if (bootstrap.recording) bootstrap.imu.push_back(sample);
}

void Pipeline::Impl::record(const Scan& scan) {
  if (!bootstrap.recording) return;
  const auto max_scans = static_cast<std::size_t>(config.init.bootstrap_max_scans);
  if (bootstrap.scans.size() >= max_scans) return stopRecording();
  bootstrap.scans.push_back(scan);
}

void Pipeline::Impl::stopRecording() {
  bootstrap.recording = false;
  bootstrap.replay_requested = false;
  std::vector<ImuSample>().swap(bootstrap.imu);
  std::vector<Scan>().swap(bootstrap.scans);
}

// Called after each IMU sample once the filter runs: the IMU-only twin follows it.
void Pipeline::Impl::followImuOnly(const ImuSample& sample, const Eigen::Vector3d& accel) {
  if (!bootstrap.recording) return;
  if (sample.t - bootstrap.start_time > config.init.bootstrap_max_span_s) return stopRecording();
  bootstrap.imu_only.propagate(std::max(0.0, sample.t - bootstrap.imu_only_time), noise);
  bootstrap.imu_only_time = std::max(bootstrap.imu_only_time, sample.t);
  bootstrap.imu_only.updateImu(sample.gyro_imu, accel, imu_model);
  watchStaticStart(sample);
}

void Pipeline::Impl::watchStaticStart(const ImuSample& sample) {
  if (!initializer.status().static_start || !bootstrap.recording) return;
  if (sample.t - bootstrap.start_time > config.init.static_check_span_s) return stopRecording();
  // The last static_duration of raw samples, as the initialiser judged rest.
  const double from = sample.t - config.init.static_duration_s;
  const auto first = std::find_if(bootstrap.imu.begin(), bootstrap.imu.end(),
                                  [from](const ImuSample& s) { return s.t >= from; });
  const std::vector<ImuSample> recent(first, bootstrap.imu.end());
  StationarityConfig still;
  still.max_rotation_rad = config.init.max_static_rotation_rad;
  still.max_velocity_m_s = config.init.max_static_velocity_change_m_s;
  still.noise_sigmas = config.init.static_noise_sigmas;
  ImuNoise noise;
  noise.gyro = imu_model.gyro_noise;
  noise.accel = imu_model.accel_noise;
  const double scale = initializer.status().accel_scale;
  if (!checkMotion(recent, scale, noise, still).still()) {
    bootstrap.motion_seen = true;  // stood at the start, now moves: the start was static
    stopRecording();
  }
}

// After a scan mostly matched against the first map, the map-based position differs from the
// IMU-only one by about dv * scan duration, dv being the error of the initial velocity guess
// (the first map is warped by dv * t, so the match only sees the jump between scans).
// A static start is confirmed when |dv| <= init/static_max_velocity; otherwise the sensor was
// moving at a (near) constant velocity, and the start is redone as a moving start with v0 = dv.
// A moving start iterates v0 += dv; when a correction grows instead of shrinking (or the
// replays run out), the best guess so far is replayed once more and kept.
void Pipeline::Impl::checkBootstrap(const ScanReport& r) {
  if (!bootstrap.recording || r.points_fused <= r.points_mapped_only) return;
  if (bootstrap.final_replay) return stopRecording();
  const double duration = r.t_last - r.t_first;
  if (!(duration > 0.0)) return;
  bootstrap.imu_only.propagate(std::max(0.0, filter_time - bootstrap.imu_only_time), noise);
  bootstrap.imu_only_time = std::max(bootstrap.imu_only_time, filter_time);
  const Eigen::Vector3d dv =
      (filter.state().p_world_imu - bootstrap.imu_only.state().p_world_imu) / duration;
  const InitConfig& c = config.init;
  const bool static_start = initializer.status().static_start;
  const double limit = static_start ? c.static_max_velocity_m_s : c.bootstrap_converged_velocity_m_s;
  if (dv.norm() <= limit) return stopRecording();
  if (static_start) {
    initializer.forceMovingStart();
    return requestReplay(bootstrap.v0_world + dv, false);
  }
  const bool improving = dv.norm() < bootstrap.best_correction;
  if (improving) {
    bootstrap.best_correction = dv.norm();
    bootstrap.best_v0_world = bootstrap.v0_world;
  }
  if (!improving) return requestReplay(bootstrap.best_v0_world, true);
  if (bootstrap.iterations >= c.bootstrap_max_replays) return stopRecording();
  requestReplay(bootstrap.v0_world + dv, false);
}

void Pipeline::Impl::requestReplay(const Eigen::Vector3d& v0_world, bool final_replay) {
  bootstrap.v0_world = v0_world;
  bootstrap.final_replay = final_replay;
  ++bootstrap.iterations;
  bootstrap.replay_requested = true;
}

std::unique_ptr<Pipeline::Impl> Pipeline::Impl::replayed(const Impl& old, bool flushing,
                                                         ProcessOutput& out) {
  auto next = std::make_unique<Impl>(old.config);
  Bootstrap& b = next->bootstrap;
  b.v0_world = old.bootstrap.v0_world;
  b.iterations = old.bootstrap.iterations;
  b.best_v0_world = old.bootstrap.best_v0_world;
  b.best_correction = old.bootstrap.best_correction;
  b.final_replay = old.bootstrap.final_replay;
  b.imu = old.bootstrap.imu;
  b.scans = old.bootstrap.scans;
  if (old.initializer.movingStartForced()) next->initializer.forceMovingStart();
  for (const ImuSample& s : b.imu) next->acceptImu(s);
  for (const Scan& s : b.scans) next->acceptScan(s);
  // Nothing of the start was published (withheld), so the replay's odometry is; its scan
  // reports repeat scans already reported and are dropped.
  ProcessOutput part =
      next->run(flushing ? std::numeric_limits<double>::infinity() : next->horizon(), flushing);
  std::move(part.odometry.begin(), part.odometry.end(), std::back_inserter(out.odometry));
  return next;
}

}  // namespace pointwise_lio::core
