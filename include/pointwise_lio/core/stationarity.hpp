// Is the sensor standing still? A vibrating robot that stands has a large per-sample IMU
// spread but does not move: what tells rest from motion is not the spread but what the samples
// integrate to. Over the window, the rotation theta(t) = integral of (omega - mean omega) and the
// velocity change v(t) = integral of (f - mean f) stay within what white noise of the measured
// per-sample std sigma produces (a Brownian bridge: max |.| < 2.3 sigma sqrt(T dt) in 99.9 % of
// windows, 3D), while walking, turning or shaking a handheld device leaves that band at once.
// A constant velocity cannot be seen by the IMU at all; the map check of the start catches it.
#pragma once

#include <vector>

#include "pointwise_lio/core/imu_noise.hpp"
#include "pointwise_lio/core/types.hpp"

namespace pointwise_lio::core {

struct StationarityConfig {
  double max_rotation_rad = 0.005;  ///< rotation allowed beyond the noise band
  double max_velocity_m_s = 0.02;   ///< velocity change allowed beyond the noise band
  double noise_sigmas = 3.0;        ///< width of the noise band, in sigma sqrt(T dt)
};

/// What a window of IMU samples integrates to, and the bounds a sensor at rest stays within.
struct MotionCheck {
  double rotation_rad = 0.0;        ///< largest |theta(t)| over the window
  double velocity_m_s = 0.0;        ///< largest |v(t)| over the window
  double rotation_bound_rad = 0.0;
  double velocity_bound_m_s = 0.0;
  bool still() const {
    return rotation_rad <= rotation_bound_rad && velocity_m_s <= velocity_bound_m_s;
  }
};

/// `accel_scale` turns the raw accel into m/s^2; `noise` is the per-sample std of the window
/// (e.g. windowNoise()). Fewer than 3 samples: an empty check that is still().
MotionCheck checkMotion(const std::vector<ImuSample>& window, double accel_scale,
                        const ImuNoise& noise, const StationarityConfig& config);

}  // namespace pointwise_lio::core
