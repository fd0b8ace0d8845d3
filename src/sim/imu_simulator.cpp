// IMU model: exact specific force and angular rate from the trajectory's derivatives, plus
// initial bias, bias random walk, white noise, per-channel clipping, unit and timing options.
#include <algorithm>
#include <cmath>

#include "pointwise_lio/sim/random.hpp"
#include "sim_internal.hpp"

namespace pointwise_lio::sim::detail {
namespace {

constexpr std::uint64_t kImuStream = 1;

/// Three draws in a fixed order (function arguments have no evaluation order).
Eigen::Vector3d normal3(Random& rng) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = rng.normal();
  return v;
}

Eigen::Vector3d clip(const Eigen::Vector3d& v, double range) {
  if (range <= 0.0) return v;
  return v.cwiseMax(-range).cwiseMin(range);
}

}  // namespace

void simulateImu(const SimConfig& config, const Trajectory& trajectory, Recording& out) {
  Random rng(config.seed, kImuStream);
  const double dt = 1.0 / config.imu_rate_hz;
  const auto count =
      static_cast<std::int64_t>(std::floor(config.duration_s * config.imu_rate_hz + 1e-9)) + 1;
  const bool noisy = !config.noise_free;
  Eigen::Vector3d b_gyro = Eigen::Vector3d::Zero(), b_accel = Eigen::Vector3d::Zero();
  if (noisy) {
    b_gyro = config.gyro_bias_initial * normal3(rng);
    b_accel = config.accel_bias_initial * normal3(rng);
  }
  out.gyro_bias_initial = b_gyro;
  out.accel_bias_initial = b_accel;
  out.imu.reserve(count);
  out.ground_truth.reserve(count);
  double last_stamp = -1e300;
  for (std::int64_t k = 0; k < count; ++k) {
    const double t = k * dt;
    const TrajectorySample truth = trajectory.evaluate(t);
    GroundTruthPose pose;
    pose.t = config.start_time_s + t;
    pose.q_world_imu = truth.q_world_imu;
    pose.p_world_imu = truth.p_world_imu;
    out.ground_truth.push_back(pose);

    // f_imu = R_world_imu^T (a_world - g_world); omega_imu exact.
    Eigen::Vector3d accel = truth.q_world_imu.conjugate() * (truth.a_world - gravityWorld());
    Eigen::Vector3d gyro = truth.omega_imu;
    if (noisy) {
      accel += b_accel + config.accel_noise_m_s2 * normal3(rng);
      gyro += b_gyro + config.gyro_noise_rad_s * normal3(rng);
      b_accel += config.accel_bias_walk * std::sqrt(dt) * normal3(rng);
      b_gyro += config.gyro_bias_walk * std::sqrt(dt) * normal3(rng);
    }
    // Timing options draw from the same stream only when enabled (default output unchanged).
    double stamp = pose.t;
    if (config.imu_time_jitter_s > 0.0) {
      const double jitter =
          std::clamp(config.imu_time_jitter_s * rng.normal(), -0.4 * dt, 0.4 * dt);
      stamp = std::max(pose.t + jitter, last_stamp + 1e-6);
    }
    if (config.imu_dropout_probability > 0.0 && rng.uniform() < config.imu_dropout_probability) {
      continue;
    }
    core::ImuSample sample;
    sample.t = stamp;
    sample.gyro_imu = clip(gyro, config.gyro_range_rad_s);
    sample.accel_imu = clip(accel, config.accel_range_m_s2);
    if (config.accel_in_g) sample.accel_imu /= kStandardGravity;
    out.imu.push_back(sample);
    last_stamp = stamp;
  }
}

}  // namespace pointwise_lio::sim::detail
