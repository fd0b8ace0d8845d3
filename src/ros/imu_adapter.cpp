// sensor_msgs/Imu -> core::ImuSample, and the IMU-vs-LiDAR clock check.
#include "pointwise_lio/ros/imu_adapter.hpp"

#include <cmath>
#include <cstdio>

namespace pointwise_lio::ros1 {
namespace {

Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }

}  // namespace

ImuAdapter::ImuAdapter(const ImuInputConfig& config) {
  config.validate();
  R_imu_msg_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      config.R_imu_msg.data());
}

ImuResult ImuAdapter::convert(const sensor_msgs::Imu& msg, double stamp_override_s) const {
  ImuResult result;
  const Eigen::Vector3d gyro_msg = toEigen(msg.angular_velocity);
  const Eigen::Vector3d accel_msg = toEigen(msg.linear_acceleration);
  if (!gyro_msg.allFinite()) {
    result.error = "NaN or Inf in angular_velocity";
    return result;
  }
  if (!accel_msg.allFinite()) {
    result.error = "NaN or Inf in linear_acceleration";
    return result;
  }
  if (accel_msg.isZero(0.0) && gyro_msg.isZero(0.0)) {
    result.error = "all-zero sample (driver placeholder or dropout)";
    return result;
  }
  const double stamp =
      std::isfinite(stamp_override_s) ? stamp_override_s : msg.header.stamp.toSec();
  if (!(stamp > 0.0)) {
    result.error = "header stamp is zero (driver did not stamp the message)";
    return result;
  }
  result.sample.t = stamp;
  result.sample.gyro_imu = R_imu_msg_ * gyro_msg;
  result.sample.accel_imu = R_imu_msg_ * accel_msg;
  result.ok = true;
  return result;
}

ClockChecker::ClockChecker(double mismatch_s, std::string imu_topic, std::string lidar_topic)
    : mismatch_s_(mismatch_s), imu_topic_(std::move(imu_topic)),
      lidar_topic_(std::move(lidar_topic)) {}

ClockCheck ClockChecker::addImuStamp(double stamp_s) {
  have_imu_ = true;
  latest_imu_s_ = stamp_s;
  return compare();
}

ClockCheck ClockChecker::addCloudStamp(double stamp_s) {
  have_cloud_ = true;
  latest_cloud_s_ = stamp_s;
  return compare();
}

ClockCheck ClockChecker::compare() {
  ClockCheck check;
  if (!have_imu_ || !have_cloud_) return last_ = check;
  check.decided = true;
  check.offset_s = latest_cloud_s_ - latest_imu_s_;
  check.mismatch = std::abs(check.offset_s) > mismatch_s_;
  if (check.mismatch) {
    char text[512];
    std::snprintf(text, sizeof(text),
                  "clock mismatch: LiDAR header stamps on %s (%.3f s) are %.3f s away from IMU "
                  "header stamps on %s (%.3f s), more than clock_mismatch_s = %.1f s: the "
                  "sensors stamp with different clocks, so no IMU data will ever cover the "
                  "scans. Fix: set time_source: receive (use arrival / bag record time), or "
                  "synchronise the sensor clocks (PTP) in the drivers.",
                  lidar_topic_.c_str(), latest_cloud_s_, check.offset_s, imu_topic_.c_str(),
                  latest_imu_s_, mismatch_s_);
    check.message = text;
  }
  return last_ = check;
}

}  // namespace pointwise_lio::ros1
