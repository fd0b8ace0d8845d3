// The LiDAR messages exactly as the real drivers publish them (field names, types, offsets,
// point_step, organisation, stamps), built from a simulated scan.
#pragma once

#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include "pointwise_lio/ros/livox_custom_msg.hpp"
#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim {

/// One scan with what its message needs.
struct ScanView {
  const core::Scan& scan;
  const ScanChannels& channels;
  const LidarSpec& lidar;
  double scan_period_s;
  std::uint32_t seq;
};

/// ouster_ros (0.10+): organised rings x columns, point_step 48: x y z @0/4/8 float32,
/// intensity @16 float32, t @20 uint32 (ns after the header stamp = scan start),
/// reflectivity @24 uint16, ring @26 uint16, ambient @28 uint16, range @32 uint32 (mm).
/// Missing returns are zeros, as the driver writes them.
sensor_msgs::PointCloud2 ousterCloud(const ScanView& v);

/// velodyne_pointcloud XYZIRT: packed x y z intensity float32, ring uint16 @16, time float32
/// @18 (s after the header stamp = scan start); point_step 22. "xyzir": without the time field,
/// point_step 18; "xyzi": pcl::PointXYZI (intensity @16, point_step 32); "xyz": pcl::PointXYZ
/// (point_step 16). Points in firing order, as the driver publishes them.
sensor_msgs::PointCloud2 velodyneCloud(const ScanView& v, const std::string& fields);

/// livox_ros_driver2 PointCloud2: packed x y z intensity float32, tag uint8 @16, line uint8
/// @17, timestamp float64 @18 (absolute ns); point_step 26.
sensor_msgs::PointCloud2 livoxCloud(const ScanView& v);

/// Hesai (HesaiLidar_General_ROS, the ROS 1 driver for the XT32): x y z @0/4/8 float32,
/// intensity @16 float32, timestamp @24 float64 (absolute s), ring @32 uint16; point_step 48.
sensor_msgs::PointCloud2 hesaiCloud(const ScanView& v);

/// Livox CustomMsg: timebase = first point (ns), offset_time ns after it.
template <class Msg>
Msg livoxCustomMsg(const ScanView& v);

/// sensor_msgs/Imu without orientation (orientation_covariance[0] = -1); the rate and
/// acceleration covariances are zero ("unknown", as many drivers publish them): the true noise
/// is not handed to the estimator.
sensor_msgs::Imu imuMessage(const Recording& rec, size_t index, std::uint32_t seq);
/// The same for one sample; `rec` needs only its config and LiDAR spec (a streamed header).
sensor_msgs::Imu imuMessage(const Recording& rec, const core::ImuSample& s, std::uint32_t seq);

/// GPS fixes: topic and frame of the simulated receiver.
inline constexpr const char* kGpsTopic = "/gps/fix";
inline constexpr const char* kGpsFrame = "gps_link";

/// sensor_msgs/NavSatFix: status FIX (GPS service), WGS84 position, ENU covariance
/// (DIAGONAL_KNOWN).
sensor_msgs::NavSatFix gpsMessage(const GpsSample& fix, std::uint32_t seq);

}  // namespace pointwise_lio::sim
