// Filter initialisation from the first IMU samples: static (gyro bias = mean gyro, gravity
// direction from the mean specific force f, accel bias along it = |f| - |g|, world frame
// gravity-aligned with yaw 0) or, when the start is moving and that is allowed, from the
// window's mean with a wider initial covariance.
// Also decides the accelerometer unit (g or m/s^2) from the norm of the mean specific force.
#pragma once

#include <string>
#include <vector>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/core/imu_noise.hpp"
#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/core/state.hpp"
#include "pointwise_lio/core/types.hpp"

namespace pointwise_lio::core {

/// Decides the unit of raw accelerometer readings from the norm of their mean at (near) rest:
/// within +-tolerance of 1 (g) or of gravity_m_s2 (m/s^2). Returns false (and leaves the
/// outputs) when the norm fits neither unit.
bool detectAccelUnit(double mean_norm, double gravity_m_s2, std::string& unit, double& scale,
                     double tolerance = 0.4);

/// R_world_imu with R * f_imu parallel to +z and zero yaw (f_imu: specific force at rest).
Eigen::Matrix3d gravityAlignedRotation(const Eigen::Vector3d& f_imu);

class Initializer {
 public:
  Initializer(const ImuConfig& imu, const InitConfig& init);
  /// Adds one raw sample (accel in the unit of the input); true once initialised.
  bool addSample(const ImuSample& raw);
  const InitStatus& status() const { return status_; }
  bool initialized() const { return status_.state == InitState::kInitialized; }
  /// Valid once initialized(): the initial state, its covariance and time.
  const State& state() const { return state_; }
  const StateCovariance& covariance() const { return covariance_; }
  double time() const { return time_; }
  /// Per-axis white noise of the initialisation window (m/s^2 for the accel).
  const ImuNoise& windowNoise() const { return noise_; }
  /// Clears the window and status (a forced moving start stays forced).
  void reset();
  /// Treats the next initialisation as a moving start whatever the IMU statistics say: the
  /// map showed motion that the IMU cannot see (constant velocity).
  void forceMovingStart() { force_moving_ = true; }
  bool movingStartForced() const { return force_moving_; }

 private:
  void tryInitialize();
  void fail(const std::string& why);

  ImuConfig imu_;
  InitConfig init_;
  std::vector<ImuSample> window_;
  InitStatus status_;
  State state_;
  StateCovariance covariance_ = StateCovariance::Identity();
  double time_ = 0.0;
  ImuNoise noise_;
  bool force_moving_ = false;
};

}  // namespace pointwise_lio::core
