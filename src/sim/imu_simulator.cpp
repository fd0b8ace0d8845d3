// IMU model: exact specific force and angular rate from the trajectory's derivatives, plus
// initial bias, bias random walk, white noise, per-channel clipping, unit and timing options.
#include <algorithm>
#include <cmath>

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

ImuGenerator::ImuGenerator(const SimConfig& config, const Trajectory& trajectory)
    : config_(config),
      trajectory_(trajectory),
      rng_(config.seed, kImuStream),
      dt_(1.0 / config.imu_rate_hz),
      count_(static_cast<std::int64_t>(std::floor(config.duration_s * config.imu_rate_hz + 1e-9)) +
             1) {
  if (!config.noise_free) {
    b_gyro_ = config.gyro_bias_initial * normal3(rng_);
    b_accel_ = config.accel_bias_initial * normal3(rng_);
  }
  gyro_bias_initial_ = b_gyro_;
  accel_bias_initial_ = b_accel_;
}

bool ImuGenerator::next(GroundTruthPose& pose, core::ImuSample& sample, bool& kept) {
  if (k_ >= count_) return false;
  const SimConfig& config = config_;
  const double t = k_ * dt_;
  ++k_;
  const TrajectorySample truth = trajectory_.evaluate(t);
  pose.t = config.start_time_s + t;
  pose.q_world_imu = truth.q_world_imu;
  pose.p_world_imu = truth.p_world_imu;

  // f_imu = R_world_imu^T (a_world - g_world); omega_imu exact.
  Eigen::Vector3d accel = truth.q_world_imu.conjugate() * (truth.a_world - gravityWorld());
  Eigen::Vector3d gyro = truth.omega_imu;
  if (!config.noise_free) {
    accel += b_accel_ + config.accel_noise_m_s2 * normal3(rng_);
    gyro += b_gyro_ + config.gyro_noise_rad_s * normal3(rng_);
    b_accel_ += config.accel_bias_walk * std::sqrt(dt_) * normal3(rng_);
    b_gyro_ += config.gyro_bias_walk * std::sqrt(dt_) * normal3(rng_);
  }
  // Timing options draw from the same stream only when enabled (default output unchanged).
  double stamp = pose.t;
  if (config.imu_time_jitter_s > 0.0) {
    const double jitter =
        std::clamp(config.imu_time_jitter_s * rng_.normal(), -0.4 * dt_, 0.4 * dt_);
    stamp = std::max(pose.t + jitter, last_stamp_ + 1e-6);
  }
  kept = !(config.imu_dropout_probability > 0.0 &&
           rng_.uniform() < config.imu_dropout_probability);
  if (!kept) return true;
  sample.t = stamp;
  sample.gyro_imu = clip(gyro, config.gyro_range_rad_s);
  sample.accel_imu = clip(accel, config.accel_range_m_s2);
  if (config.accel_in_g) sample.accel_imu /= kStandardGravity;
  last_stamp_ = stamp;
  return true;
}

void simulateImu(const SimConfig& config, const Trajectory& trajectory, Recording& out) {
  ImuGenerator imu(config, trajectory);
  out.gyro_bias_initial = imu.gyroBiasInitial();
  out.accel_bias_initial = imu.accelBiasInitial();
  out.imu.reserve(imu.count());
  out.ground_truth.reserve(imu.count());
  GroundTruthPose pose;
  core::ImuSample sample;
  bool kept = false;
  while (imu.next(pose, sample, kept)) {
    out.ground_truth.push_back(pose);
    if (kept) out.imu.push_back(sample);
  }
  out.imu_count = out.imu.size();
}

}  // namespace pointwise_lio::sim::detail
