// Plain measurement types shared by the core, the simulator and the ROS adapter.
// Units: SI (s, m, rad/s, m/s^2). Times are absolute seconds as double.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pointwise_lio::core {

/// One IMU sample in the IMU frame, already converted to SI units.
struct ImuSample {
  double t = 0.0;                                      ///< s, absolute
  Eigen::Vector3d gyro_imu = Eigen::Vector3d::Zero();  ///< rad/s
  Eigen::Vector3d accel_imu = Eigen::Vector3d::Zero(); ///< m/s^2 (specific force)
};

/// One LiDAR return in the LiDAR frame with its own sampling time.
struct TimedPoint {
  double t = 0.0;                                      ///< s, absolute
  Eigen::Vector3f p_lidar = Eigen::Vector3f::Zero();   ///< m, LiDAR frame
  float intensity = 0.0f;
};

/// The points of one LiDAR message, any order of times.
struct Scan {
  double stamp = 0.0;  ///< s, header stamp of the message (for reporting)
  std::vector<TimedPoint> points;
};

}  // namespace pointwise_lio::core
