#include "pointwise_lio/core/stationarity.hpp"

#include <algorithm>
#include <cmath>

namespace pointwise_lio::core {
namespace {

/// rms over the axes of a per-axis std.
double rms(const Eigen::Vector3d& sigma) { return std::sqrt(sigma.squaredNorm() / 3.0); }

}  // namespace

MotionCheck checkMotion(const std::vector<ImuSample>& window, double accel_scale,
                        const ImuNoise& noise, const StationarityConfig& config) {
  MotionCheck check;
  check.rotation_bound_rad = config.max_rotation_rad;
  check.velocity_bound_m_s = config.max_velocity_m_s;
  if (window.size() < 3) return check;
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero(), accel_mean = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window) {
    gyro_mean += s.gyro_imu;
    accel_mean += s.accel_imu * accel_scale;
  }
  const double n = static_cast<double>(window.size());
  gyro_mean /= n;
  accel_mean /= n;
  // Rectangle rule on the sample intervals: theta and v at each sample time.
  Eigen::Vector3d theta = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k < window.size(); ++k) {
    const double dt = window[k].t - window[k - 1].t;
    theta += (window[k - 1].gyro_imu - gyro_mean) * dt;
    v += (window[k - 1].accel_imu * accel_scale - accel_mean) * dt;
    check.rotation_rad = std::max(check.rotation_rad, theta.norm());
    check.velocity_m_s = std::max(check.velocity_m_s, v.norm());
  }
  const double span = window.back().t - window.front().t;
  const double root_t_dt = std::sqrt(span * span / (n - 1.0));  // sqrt(T * mean dt)
  check.rotation_bound_rad += config.noise_sigmas * rms(noise.gyro) * root_t_dt;
  check.velocity_bound_m_s += config.noise_sigmas * rms(noise.accel) * root_t_dt;
  return check;
}

}  // namespace pointwise_lio::core
