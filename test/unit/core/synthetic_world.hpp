// A small synthetic world for estimator tests, independent of the simulator library: a box room
// with two pillars, a smooth 6-DoF trajectory that starts at rest at the origin with identity
// orientation (so the estimator's world frame equals this one), exact or noisy IMU samples and
// a spinning 16-ring LiDAR whose columns share one time each.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/core/so3.hpp"
#include "pointwise_lio/core/types.hpp"

namespace pointwise_lio::core::test {

/// The pipeline config the synthetic-world tests run with: the world's LiDAR 0.1 m above the
/// IMU and its IMU noise.
inline PipelineConfig syntheticWorldConfig() {
  PipelineConfig c;
  c.lidar.extrinsic_translation = {0.0, 0.0, 0.1};
  c.imu.gyro_noise_rad_s = 0.005;
  c.imu.accel_noise_m_s2 = 0.05;
  return c;
}

struct Pose {
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
};

struct SyntheticConfig {
  double duration_s = 6.0;
  double static_s = 1.0;          ///< at rest at the start
  double motion_scale = 1.0;      ///< amplitude of the motion
  double imu_rate_hz = 200.0;
  double gyro_noise = 0.0;
  double accel_noise = 0.0;
  double range_noise = 0.0;
  double gyro_clip = 1e9;         ///< per-channel clipping
  double spin_rate = 0.0;         ///< extra yaw rate about z after the static phase (rad/s)
  /// Constant velocity from the first sample on (m/s, world frame): invisible to the IMU.
  Eigen::Vector3d constant_velocity = Eigen::Vector3d::Zero();
  int rings = 16;
  int columns = 512;
  double scan_period_s = 0.1;
  double t0 = 100.0;              ///< absolute time of the first sample
  unsigned seed = 7;
};

inline double ramp(double t, double t_static) {
  const double u = std::clamp(t - t_static, 0.0, 1.0);
  return 0.5 * (1.0 - std::cos(M_PI * u));  // 0 at rest, smooth start
}

/// Ground-truth pose at time t (relative to t0).
inline Pose truePose(const SyntheticConfig& c, double t) {
  const double e = ramp(t, c.static_s) * c.motion_scale;
  const double tm = std::max(0.0, t - c.static_s);
  Pose pose;
  pose.p_world_imu = e * Eigen::Vector3d(1.5 * std::sin(0.7 * tm), 1.0 * std::sin(0.9 * tm),
                                         0.3 * std::sin(1.3 * tm)) +
                     c.constant_velocity * t;
  Eigen::Vector3d phi = e * Eigen::Vector3d(0.2 * std::sin(1.1 * tm), 0.15 * std::sin(1.7 * tm),
                                            0.6 * std::sin(0.5 * tm));
  pose.R_world_imu = so3::Exp(Eigen::Vector3d(0, 0, c.spin_rate * tm * tm / (tm + 1.0))) *
                     so3::Exp(phi);
  return pose;
}

/// Exact IMU sample (gyro rad/s, specific force m/s^2) by central differences of truePose.
inline ImuSample trueImu(const SyntheticConfig& c, double t) {
  const double h = 1e-4;
  const Pose a = truePose(c, t - h), b = truePose(c, t), d = truePose(c, t + h);
  ImuSample s;
  s.t = c.t0 + t;
  s.gyro_imu = so3::Log(a.R_world_imu.transpose() * d.R_world_imu) / (2 * h);
  const Eigen::Vector3d acc_world =
      (d.p_world_imu - 2 * b.p_world_imu + a.p_world_imu) / (h * h);
  s.accel_imu = b.R_world_imu.transpose() * (acc_world - Eigen::Vector3d(0, 0, -9.81));
  return s;
}

inline std::vector<ImuSample> makeImu(const SyntheticConfig& c) {
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> out;
  const int count = static_cast<int>(c.duration_s * c.imu_rate_hz) + 1;
  for (int i = 0; i < count; ++i) {
    ImuSample s = trueImu(c, i / c.imu_rate_hz);
    for (int k = 0; k < 3; ++k) {
      s.gyro_imu[k] = std::clamp(s.gyro_imu[k] + c.gyro_noise * n(rng), -c.gyro_clip, c.gyro_clip);
      s.accel_imu[k] += c.accel_noise * n(rng);
    }
    out.push_back(s);
  }
  return out;
}

/// Distance along the unit ray to the room walls or the pillars (axis-aligned boxes).
inline double castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d room_min(-12, -9, -1.5), room_max(14, 10, 4.5);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {  // inside the room: exit distance
    if (std::abs(d[k]) < 1e-12) continue;
    const double t = ((d[k] > 0 ? room_max[k] : room_min[k]) - o[k]) / d[k];
    if (t > 0) best = std::min(best, t);
  }
  const Eigen::Vector3d boxes[3][2] = {{{3, 2, -1.5}, {4, 3.5, 4.5}},
                                       {{-5, -4, -1.5}, {-3.5, -3, 1.0}},
                                       {{-2, 4, -1.5}, {0, 6, 2.0}}};
  for (const auto& box : boxes) {  // slab test, entry distance
    double t_in = -1e9, t_out = 1e9;
    for (int k = 0; k < 3; ++k) {
      const double inv = 1.0 / (std::abs(d[k]) < 1e-12 ? 1e-12 : d[k]);
      double t1 = (box[0][k] - o[k]) * inv, t2 = (box[1][k] - o[k]) * inv;
      if (t1 > t2) std::swap(t1, t2);
      t_in = std::max(t_in, t1);
      t_out = std::min(t_out, t2);
    }
    if (t_in <= t_out && t_in > 0) best = std::min(best, t_in);
  }
  return best;
}

/// Scans of a spinning LiDAR mounted at T_imu_lidar = (identity, p_imu_lidar).
inline std::vector<Scan> makeScans(const SyntheticConfig& c,
                                   const Eigen::Vector3d& p_imu_lidar = {0, 0, 0.1}) {
  std::mt19937 rng(c.seed + 1);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Scan> scans;
  for (double ts = 0.0; ts + c.scan_period_s <= c.duration_s + 1e-9; ts += c.scan_period_s) {
    Scan scan;
    scan.stamp = c.t0 + ts;
    for (int col = 0; col < c.columns; ++col) {
      const double t = ts + c.scan_period_s * col / c.columns;
      const Pose pose = truePose(c, t);
      const double az = 2 * M_PI * col / c.columns;
      for (int ring = 0; ring < c.rings; ++ring) {
        const double el = (-15.0 + 30.0 * ring / (c.rings - 1)) * M_PI / 180.0;
        const Eigen::Vector3d d_lidar(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                      std::sin(el));
        const Eigen::Vector3d o = pose.R_world_imu * p_imu_lidar + pose.p_world_imu;
        const double range = castRay(o, pose.R_world_imu * d_lidar) + c.range_noise * n(rng);
        TimedPoint p;
        p.t = c.t0 + t;
        p.p_lidar = (range * d_lidar).cast<float>();
        scan.points.push_back(p);
      }
    }
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace pointwise_lio::core::test
