// The text files of a recording folder (ROS-free): ground_truth.tum, meta.yaml and
// pointwise_lio.yaml (the odometry's parameters for the recording, nested YAML as in config/).
#pragma once

#include <fstream>
#include <string>

#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim {

/// How the bag encodes the recording (decided by the bag writer, described in meta.yaml).
struct BagDescription {
  std::string cloud_message_type = "sensor_msgs/PointCloud2";
  std::string cloud_layout;       ///< e.g. "ouster_ros: x y z intensity t(uint32 ns) ..."
  std::string time_field = "t";   ///< per-point time field; "none" without one
  std::string compression = "none";
  double write_time_s = 0.0;      ///< wall-clock time of writing the bag
  double bag_size_mb = 0.0;
};

/// "t x y z qx qy qz qw" per line at the IMU rate (IMU frame in the world frame, IMU clock).
void writeGroundTruthTum(const std::string& path, const Recording& rec);

/// The same file written one pose at a time (for simulateStream()).
class GroundTruthTumWriter {
 public:
  explicit GroundTruthTumWriter(const std::string& path);  ///< throws when it cannot open
  void add(const GroundTruthPose& pose);
  void close();  ///< throws when a write failed

 private:
  std::ofstream out_;
};
/// Everything about the recording: scene, trajectory, sensor, topics, layout, extrinsic,
/// IMU ranges/units/noise, seed, duration, generation time.
void writeMetaYaml(const std::string& path, const Recording& rec, const BagDescription& bag);
/// The odometry's parameters for this recording (topics, imu/*, lidar/*, cloud/*).
void writeOdometryYaml(const std::string& path, const Recording& rec, const BagDescription& bag);

}  // namespace pointwise_lio::sim
