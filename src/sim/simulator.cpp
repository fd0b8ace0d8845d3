// simulate(): scene + trajectory + IMU + LiDAR models -> a Recording.
#include "pointwise_lio/sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim_internal.hpp"

namespace pointwise_lio::sim {

Recording simulate(const SimConfig& config) { return simulate(config, ScanSink()); }

namespace {

Trajectory trajectoryFor(const SimConfig& config, const Scene& scene) {
  TrajectoryOptions options;
  options.duration_s = config.duration_s;
  options.static_start_s = config.static_start_s;
  options.moving_start = config.moving_start;
  return makeTrajectory(config.trajectory, scene.track(), options);
}

/// The recording without samples: config, LiDAR spec, scan period, the true and nominal
/// extrinsic, the IMU's and LiDAR's drawn imperfections and the movers.
Recording header(const SimConfig& config, const Scene& scene, const LidarModel& lidar) {
  Recording out;
  out.config = config;
  out.lidar = lidar.spec();
  out.scan_period_s = lidar.spec().scan_period_s;
  out.imu_truth = detail::drawImuTruth(config);
  detail::setExtrinsics(config, lidar.spec(), out.imu_truth, out);
  out.lidar_truth = detail::drawLidarTruth(config, lidar.spec());
  for (const Mover& m : makeMovers(scene, out.lidar_truth.model.movers, config.seed)) {
    out.lidar_truth.movers.push_back(m.description);
  }
  return out;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Recording simulate(const SimConfig& config, const ScanSink& on_scan) {
  const auto wall_start = std::chrono::steady_clock::now();
  validate(config);
  const Scene scene = makeScene(config.scene);
  const LidarModel lidar(config.lidar, config.lidar_columns);
  const Trajectory trajectory = trajectoryFor(config, scene);
  Recording out = header(config, scene, lidar);
  detail::simulateImu(config, trajectory, out);
  detail::simulateGps(config, trajectory, out);
  if (config.lidar_enabled) detail::simulateLidar(config, trajectory, scene, lidar, out, on_scan);
  out.generation_time_s = secondsSince(wall_start);
  return out;
}

Recording simulateStream(const SimConfig& config, const RecordingStream& stream) {
  const auto wall_start = std::chrono::steady_clock::now();
  validate(config);
  const Scene scene = makeScene(config.scene);
  const LidarModel lidar(config.lidar, config.lidar_columns);
  const Trajectory trajectory = trajectoryFor(config, scene);
  Recording out = header(config, scene, lidar);
  detail::ImuGenerator imu(config, trajectory);
  detail::GpsGenerator gps(config, trajectory);
  out.gyro_bias_initial = imu.gyroBiasInitial();
  out.accel_bias_initial = imu.accelBiasInitial();
  if (stream.on_start) stream.on_start(out);
  // Poses up to `t` (trajectory time): one IMU period past a sweep end covers every sample
  // stamped before it, also with time jitter (at most 0.4 periods).
  // GPS fixes go before the first pose after them.
  auto emitGpsUntil = [&](double t_absolute) {
    GpsSample fix;
    bool kept = false;
    while (gps.nextTime() <= t_absolute && gps.next(fix, kept)) {
      out.gps_count += kept;
      if (kept && stream.on_gps) stream.on_gps(fix);
    }
  };
  auto emitImuUntil = [&](double t) {
    GroundTruthPose pose;
    core::ImuSample sample;
    bool kept = false;
    while (imu.nextTime() <= t) {
      emitGpsUntil(config.start_time_s + imu.nextTime());
      if (!imu.next(pose, sample, kept)) break;
      out.imu_count += kept;
      if (stream.on_imu) stream.on_imu(pose, kept ? &sample : nullptr);
    }
  };
  const double period = 1.0 / config.imu_rate_hz;
  if (config.lidar_enabled) {
    const ScanSink sink = [&](const Recording&, const core::Scan& scan, const ScanChannels& ch) {
      if (stream.on_scan) stream.on_scan(scan, ch);
    };
    detail::simulateLidar(config, trajectory, scene, lidar, out, sink,
                          [&](double sweep_end_s) { emitImuUntil(sweep_end_s + period); });
  }
  emitImuUntil(std::numeric_limits<double>::infinity());
  emitGpsUntil(std::numeric_limits<double>::infinity());
  out.imu_truth = imu.truth();  // with the measured stds
  out.generation_time_s = secondsSince(wall_start);
  return out;
}

}  // namespace pointwise_lio::sim
