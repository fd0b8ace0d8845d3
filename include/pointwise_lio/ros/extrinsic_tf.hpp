// The LiDAR-IMU extrinsic from a TF tree (lidar/extrinsic_from_tf: true), for the node (a
// tf2_ros::Buffer fed by /tf_static) and the offline runner (a tf2::BufferCore filled from the
// bag's /tf_static).
//
// Direction: T_imu_lidar maps a point from the LiDAR frame into the IMU frame (p_imu = R p_lidar
// + t; t is the LiDAR origin in the IMU frame), the same as lidar/extrinsic_*. In TF it is
// lookupTransform(target = imu_frame, source = lidar_frame): a transform published with
// header.frame_id = imu_frame and child_frame_id = lidar_frame has exactly these values, and any
// chain linking the two frames (imu_link <- base_link -> velodyne) works as well.
#pragma once

#include <rosbag/bag.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <string>

#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::ros1 {

struct ExtrinsicLookup {
  bool ok = false;
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  std::string error;  ///< why not (names both frames and the frames the buffer knows)
};

/// The latest T_imu_lidar the buffer holds.
ExtrinsicLookup lookupExtrinsic(const tf2::BufferCore& buffer, const std::string& imu_frame,
                                const std::string& lidar_frame);

/// Writes T_imu_lidar into lidar/extrinsic_translation and lidar/extrinsic_rotation.
void setExtrinsic(core::LidarConfig& lidar, const Eigen::Isometry3d& T_imu_lidar);

/// Puts every transform of the bag's /tf_static into `buffer` (as static); returns how many.
std::size_t loadStaticTf(const rosbag::Bag& bag, tf2::BufferCore& buffer);

/// "translation [x y z] m, quaternion xyzw [qx qy qz qw]" for the log.
std::string describeTransform(const Eigen::Isometry3d& T);

/// The message shown while the transform is missing.
std::string waitingForExtrinsicMessage(const std::string& imu_frame, const std::string& lidar_frame,
                                       const std::string& error);

}  // namespace pointwise_lio::ros1
