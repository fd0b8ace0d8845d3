// simulate(): scene + trajectory + IMU + LiDAR models -> a Recording.
#include "pointwise_lio/sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim_internal.hpp"

namespace pointwise_lio::sim {
namespace {

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) {
    throw std::invalid_argument(field + ": " + rule + " (got " + std::to_string(value) + ")");
  }
}

void validateGps(const GpsSimConfig& g) {
  require(g.rate_hz >= 0.1 && g.rate_hz <= 50.0, "gps_rate", "must be in [0.1, 50] Hz", g.rate_hz);
  require(std::isfinite(g.horizontal_noise_m) && g.horizontal_noise_m >= 0.0, "gps_noise",
          "horizontal std must be >= 0 m", g.horizontal_noise_m);
  require(std::isfinite(g.vertical_noise_m) && g.vertical_noise_m >= 0.0, "gps_noise",
          "vertical std must be >= 0 m", g.vertical_noise_m);
  for (const auto& [start, end] : g.outages) {
    require(std::isfinite(start) && std::isfinite(end) && end >= start, "gps_outage",
            "each outage needs start <= end (s)", end - start);
  }
  require(g.outage_rate_per_s >= 0.0 && g.outage_rate_per_s <= 1.0, "gps_outage_rate",
          "must be in [0, 1] per s", g.outage_rate_per_s);
  require(g.outage_duration_s > 0.0, "gps_outage_duration", "must be > 0 s",
          g.outage_duration_s);
  require(std::abs(g.origin_latitude_deg) <= 89.0, "gps_origin", "latitude must be in [-89, 89]",
          g.origin_latitude_deg);
  require(std::abs(g.origin_longitude_deg) <= 180.0, "gps_origin",
          "longitude must be in [-180, 180]", g.origin_longitude_deg);
  require(std::isfinite(g.yaw_enu_world_rad), "gps_yaw", "must be finite", g.yaw_enu_world_rad);
  require(g.lever_arm_imu.allFinite(), "gps_lever_arm", "must be finite", 0.0);
}

}  // namespace

void validate(const SimConfig& c) {
  require(std::isfinite(c.duration_s) && c.duration_s > 0.0 && c.duration_s <= 3600.0,
          "duration", "must be in (0, 3600] s", c.duration_s);
  require(c.moving_start || c.duration_s >= c.static_start_s + 0.5, "duration",
          "must exceed static_start_s by at least 0.5 s", c.duration_s);
  require(c.static_start_s >= 0.0, "static_start_s", "must be >= 0", c.static_start_s);
  require(c.imu_rate_hz >= 100.0 && c.imu_rate_hz <= 400.0, "imu_rate", "must be in [100, 400] Hz",
          c.imu_rate_hz);
  require(c.gyro_range_rad_s > 0.0, "gyro_range", "must be > 0 rad/s", c.gyro_range_rad_s);
  require(c.accel_range_m_s2 > 0.0, "accel_range", "must be > 0 m/s^2", c.accel_range_m_s2);
  for (auto [name, v] : {std::pair<const char*, double>{"gyro_noise", c.gyro_noise_rad_s},
                         {"accel_noise", c.accel_noise_m_s2},
                         {"gyro_bias_walk", c.gyro_bias_walk},
                         {"accel_bias_walk", c.accel_bias_walk},
                         {"gyro_bias_initial", c.gyro_bias_initial},
                         {"accel_bias_initial", c.accel_bias_initial},
                         {"imu_time_jitter", c.imu_time_jitter_s},
                         {"range_noise", c.range_noise_m}}) {
    require(std::isfinite(v) && v >= 0.0, name, "must be >= 0", v);
  }
  require(c.imu_dropout_probability >= 0.0 && c.imu_dropout_probability < 1.0,
          "imu_dropout_probability", "must be in [0, 1)", c.imu_dropout_probability);
  require(c.dropout_probability >= 0.0 && c.dropout_probability < 1.0, "dropout_probability",
          "must be in [0, 1)", c.dropout_probability);
  require(std::abs(c.lidar_time_offset_s) < 1.0, "lidar_time_offset", "must be within +-1 s",
          c.lidar_time_offset_s);
  require(std::abs(c.q_imu_lidar.norm() - 1.0) < 1e-6, "q_imu_lidar", "must be a unit quaternion",
          c.q_imu_lidar.norm());
  require(c.start_time_s >= 1.0, "start_time", "must be >= 1 s (ROS time 0 means unset)",
          c.start_time_s);
  if (c.gps.enable) validateGps(c.gps);
}

Recording simulate(const SimConfig& config) { return simulate(config, ScanSink()); }

namespace {

Trajectory trajectoryFor(const SimConfig& config, const Scene& scene) {
  TrajectoryOptions options;
  options.duration_s = config.duration_s;
  options.static_start_s = config.static_start_s;
  options.moving_start = config.moving_start;
  return makeTrajectory(config.trajectory, scene.track(), options);
}

/// The recording without samples: config, LiDAR spec, scan period, extrinsic actually used.
Recording header(const SimConfig& config, const LidarModel& lidar) {
  Recording out;
  out.config = config;
  out.lidar = lidar.spec();
  out.scan_period_s = lidar.spec().scan_period_s;
  if (config.use_model_extrinsic) {
    out.p_imu_lidar = lidar.spec().p_imu_lidar;
    out.q_imu_lidar = Eigen::Quaterniond(lidar.spec().R_imu_lidar);
  } else {
    out.p_imu_lidar = config.p_imu_lidar;
    out.q_imu_lidar = config.q_imu_lidar.normalized();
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
  Recording out = header(config, lidar);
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
  Recording out = header(config, lidar);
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
  out.generation_time_s = secondsSince(wall_start);
  return out;
}

}  // namespace pointwise_lio::sim
