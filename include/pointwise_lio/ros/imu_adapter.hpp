// sensor_msgs/Imu -> core::ImuSample (rad/s, IMU frame; accel unit left to the core's detection
// unless imu/accel_unit is configured), and a checker that notices IMU and LiDAR header stamps on
// different clocks. Neither logs: results carry the reason text, the caller logs it.
#pragma once

#include <sensor_msgs/Imu.h>

#include <Eigen/Core>
#include <limits>
#include <string>

#include "pointwise_lio/core/types.hpp"
#include "pointwise_lio/ros/input_config.hpp"

namespace pointwise_lio::ros1 {

struct ImuResult {
  bool ok = false;
  std::string error;  ///< why the sample was refused, e.g. "NaN in angular_velocity"
  core::ImuSample sample;
};

class ImuAdapter {
 public:
  /// Throws core::ConfigError when R_imu_msg is not a rotation.
  explicit ImuAdapter(const ImuInputConfig& config);
  /// stamp_override_s (finite) replaces the header stamp (time_source: receive).
  ImuResult convert(const sensor_msgs::Imu& msg,
                    double stamp_override_s = std::numeric_limits<double>::quiet_NaN()) const;

 private:
  Eigen::Matrix3d R_imu_msg_;
};

struct ClockCheck {
  bool decided = false;   ///< both streams seen
  bool mismatch = false;
  double offset_s = 0.0;  ///< LiDAR header stamp minus latest IMU header stamp
  std::string message;    ///< plain-language diagnosis with the fix, set when mismatch
};

/// Compares the stamps of the two streams (latest LiDAR vs latest IMU), whichever arrives
/// first; each add returns the check once both streams were seen.
class ClockChecker {
 public:
  ClockChecker(double mismatch_s, std::string imu_topic, std::string lidar_topic);
  ClockCheck addImuStamp(double stamp_s);
  ClockCheck addCloudStamp(double stamp_s);
  const ClockCheck& last() const { return last_; }

 private:
  ClockCheck compare();

  double mismatch_s_;
  std::string imu_topic_;
  std::string lidar_topic_;
  bool have_imu_ = false;
  bool have_cloud_ = false;
  double latest_imu_s_ = 0.0;
  double latest_cloud_s_ = 0.0;
  ClockCheck last_;
};

}  // namespace pointwise_lio::ros1
