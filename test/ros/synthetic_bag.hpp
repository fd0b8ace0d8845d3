// Test helper: the synthetic recording (synthetic_scene.hpp) as ROS messages and a bag writer,
// shared by make_test_bag (the rostests' bag) and the offline-runner gtests.
// /imu: sensor_msgs/Imu at 200 Hz (frame imu_link, m/s^2, rad/s, small white noise);
// /points: sensor_msgs/PointCloud2 at 10 Hz, Ouster-like fields x y z intensity (float32),
//   t (uint32, ns since the header stamp = sweep start), ring (uint16), frame lidar_link, or
//   livox_ros_driver2/CustomMsg; optionally /gps/fix: sensor_msgs/NavSatFix at 5 Hz of the
//   ground-truth IMU position (ENU = world frame at kGpsOrigin, 2 cm noise, DIAGONAL_KNOWN).
#pragma once

#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "pointwise_lio/ros/livox_custom_msg.hpp"
#include "synthetic_scene.hpp"

namespace pointwise_lio::test {

inline sensor_msgs::Imu imuMessage(const SceneSettings& s, double t, std::mt19937& rng) {
  std::normal_distribution<double> gyro_noise(0.0, 0.002), accel_noise(0.0, 0.02);
  Eigen::Vector3d gyro, acc;
  pointwise_lio::test::imuAt(s, t, gyro, acc);
  sensor_msgs::Imu msg;
  msg.header.stamp = ros::Time(t);
  msg.header.frame_id = "imu_link";
  msg.orientation_covariance[0] = -1.0;
  msg.angular_velocity.x = gyro.x() + gyro_noise(rng);
  msg.angular_velocity.y = gyro.y() + gyro_noise(rng);
  msg.angular_velocity.z = gyro.z() + gyro_noise(rng);
  msg.linear_acceleration.x = acc.x() + accel_noise(rng);
  msg.linear_acceleration.y = acc.y() + accel_noise(rng);
  msg.linear_acceleration.z = acc.z() + accel_noise(rng);
  return msg;
}

inline void addField(sensor_msgs::PointCloud2& msg, const char* name, std::uint32_t offset,
                     std::uint8_t type) {
  sensor_msgs::PointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = type;
  field.count = 1;
  msg.fields.push_back(field);
}

inline sensor_msgs::PointCloud2 cloudMessage(const std::vector<LidarPoint>& points,
                                             double t_start) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = ros::Time(t_start);
  msg.header.frame_id = "lidar_link";
  using sensor_msgs::PointField;
  addField(msg, "x", 0, PointField::FLOAT32);
  addField(msg, "y", 4, PointField::FLOAT32);
  addField(msg, "z", 8, PointField::FLOAT32);
  addField(msg, "intensity", 12, PointField::FLOAT32);
  addField(msg, "t", 16, PointField::UINT32);
  addField(msg, "ring", 20, PointField::UINT16);
  msg.point_step = 24;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(points.size());
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.assign(msg.row_step, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* out = msg.data.data() + i * msg.point_step;
    const float intensity = 100.0f;
    const auto t_ns = static_cast<std::uint32_t>(std::lround((points[i].t - t_start) * 1e9));
    const auto ring = static_cast<std::uint16_t>(points[i].ring);
    std::memcpy(out, points[i].p_lidar.data(), 12);
    std::memcpy(out + 12, &intensity, 4);
    std::memcpy(out + 16, &t_ns, 4);
    std::memcpy(out + 20, &ring, 2);
  }
  return msg;
}

inline pointwise_lio::ros1::livox2::CustomMsg livoxMessage(const std::vector<LidarPoint>& points,
                                                           double t_start) {
  pointwise_lio::ros1::livox2::CustomMsg msg;
  msg.header.stamp = ros::Time(t_start);
  msg.header.frame_id = "lidar_link";
  msg.timebase = static_cast<std::uint64_t>(std::llround(t_start * 1e9));
  msg.point_num = static_cast<std::uint32_t>(points.size());
  for (const LidarPoint& p : points) {
    pointwise_lio::ros1::livox2::CustomPoint out;
    out.offset_time = static_cast<std::uint32_t>(std::lround((p.t - t_start) * 1e9));
    out.x = p.p_lidar.x();
    out.y = p.p_lidar.y();
    out.z = p.p_lidar.z();
    out.reflectivity = 100;
    out.line = static_cast<std::uint8_t>(p.ring);
    msg.points.push_back(out);
  }
  return msg;
}

/// Latitude, longitude (deg), ellipsoidal altitude (m) of the world origin for the GPS fixes.
constexpr double kGpsOrigin[3] = {48.137, 11.575, 520.0};

/// Spherical small-offset approximation of ENU -> WGS84 (mm-level over the few metres here).
inline sensor_msgs::NavSatFix gpsMessage(const Eigen::Vector3d& p_enu, double t,
                                         std::mt19937& rng) {
  constexpr double kEarthRadius = 6378137.0;
  std::normal_distribution<double> noise(0.0, 0.02);
  const double e = p_enu.x() + noise(rng), n = p_enu.y() + noise(rng), u = p_enu.z() + noise(rng);
  sensor_msgs::NavSatFix msg;
  msg.header.stamp = ros::Time(t);
  msg.header.frame_id = "gps_link";
  msg.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  msg.latitude = kGpsOrigin[0] + n / kEarthRadius * 180.0 / M_PI;
  msg.longitude =
      kGpsOrigin[1] + e / (kEarthRadius * std::cos(kGpsOrigin[0] * M_PI / 180.0)) * 180.0 / M_PI;
  msg.altitude = kGpsOrigin[2] + u;
  msg.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  msg.position_covariance[0] = msg.position_covariance[4] = msg.position_covariance[8] = 4e-4;
  return msg;
}

struct BagOptions {
  double duration_s = 8.0;
  bool livox = false;
  bool gps = false;  ///< /gps/fix at 5 Hz; the 3rd message has NO_FIX, the 5th a NaN latitude
};

/// Writes the recording; returns the number of sweeps written.
inline int writeSyntheticBag(const std::string& path, const BagOptions& options) {
  const SceneSettings s;
  std::mt19937 rng(7);
  std::mt19937 gps_rng(11);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const int imu_count = static_cast<int>(options.duration_s * s.imu_rate_hz);
  const int scan_count = static_cast<int>(options.duration_s / s.scan_period_s);
  int next_scan = 0;
  int gps_count = 0;
  for (int i = 0; i < imu_count; ++i) {
    const double t = s.t0 + i / s.imu_rate_hz;
    // A sweep is written when it is complete, as a driver publishes it.
    while (next_scan < scan_count && s.t0 + (next_scan + 1) * s.scan_period_s <= t) {
      const double t_start = s.t0 + next_scan * s.scan_period_s;
      const auto points = sweep(s, t_start);
      const ros::Time when(t_start + s.scan_period_s);
      if (options.livox)
        bag.write("/points", when, livoxMessage(points, t_start));
      else
        bag.write("/points", when, cloudMessage(points, t_start));
      ++next_scan;
    }
    bag.write("/imu", ros::Time(t), imuMessage(s, t, rng));
    if (options.gps && i % 40 == 0) {  // 5 Hz
      sensor_msgs::NavSatFix fix = gpsMessage(groundTruth(s, t).p_world_imu, t, gps_rng);
      if (gps_count == 2) fix.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
      if (gps_count == 4) fix.latitude = std::nan("");
      bag.write("/gps/fix", ros::Time(t), fix);
      ++gps_count;
    }
  }
  bag.close();
  return next_scan;
}

}  // namespace pointwise_lio::test
