// Writes a Recording as a ROS 1 bag through the rosbag C++ API: IMU and LiDAR messages in
// the real drivers' layouts (and GPS fixes as sensor_msgs/NavSatFix on /gps/fix when
// enabled), in record-time order (IMU at its stamp, a scan when its sweep ends). Deterministic: the same recording gives the same bytes. Scans can be streamed in as
// simulate() makes them (BagWriter), so long recordings need little memory.
#pragma once

#include <rosbag/bag.h>

#include <chrono>
#include <deque>
#include <string>

#include "pointwise_lio/sim/recording_files.hpp"
#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim {

struct BagOptions {
  bool livox_custom_msg = false;  ///< Livox: CustomMsg instead of PointCloud2
  int livox_driver = 0;           ///< CustomMsg package: 1 | 2 (0: Avia 1, Mid-360 2)
  /// Velodyne point fields: xyzirt (velodyne_pointcloud), xyzir (old drivers, no time), xyzi
  /// (pcl::PointXYZI, point_step 32) or xyz (pcl::PointXYZ, point_step 16); other models
  /// "default" only.
  std::string cloud_fields = "default";
  std::string compression = "none";  ///< none | bz2 | lz4
};

class BagWriter {
 public:
  /// `rec` (every call): the recording with its IMU samples and LiDAR spec complete; its
  /// scans may be empty (streaming). Throws std::invalid_argument for options that do not fit
  /// the LiDAR.
  BagWriter(const std::string& path, const Recording& rec, const BagOptions& options);
  /// Writes the IMU samples recorded before this scan ends, then the scan.
  void addScan(const Recording& rec, const core::Scan& scan, const ScanChannels& channels);
  /// Writes the remaining IMU samples, closes the bag; what was written, for meta.yaml.
  BagDescription finish(const Recording& rec);

  // Streaming (simulateStream): `header` has no samples; IMU samples are queued and written
  // in time order before the first scan whose sweep ends after them. Same bytes as above.
  void addImu(const Recording& header, const core::ImuSample& sample);
  void addGps(const Recording& header, const GpsSample& fix);
  void addStreamedScan(const Recording& header, const core::Scan& scan,
                       const ScanChannels& channels);
  BagDescription finishStreamed(const Recording& header);

 private:
  void writeImuUntil(const Recording& rec, double t);
  void writePendingImuUntil(const Recording& header, double t);
  void writeGps(const GpsSample& fix);
  void writeScanMessage(const Recording& rec, const core::Scan& scan,
                        const ScanChannels& channels);
  BagDescription described();  ///< after closing: write time and size
  std::string path_;
  BagOptions options_;
  BagDescription description_;
  rosbag::Bag bag_;
  std::size_t next_imu_ = 0;  ///< IMU messages written (their seq)
  std::deque<core::ImuSample> pending_imu_;
  std::size_t next_gps_ = 0;  ///< GPS messages written (their seq)
  std::deque<GpsSample> pending_gps_;
  std::uint32_t scan_seq_ = 0;
  double busy_s_ = 0.0;  ///< wall time spent writing
};

/// What writeBag() would write (message type, layout, time field) without writing.
BagDescription describeBag(const Recording& rec, const BagOptions& options);

/// All of a stored recording at once.
BagDescription writeBag(const std::string& path, const Recording& rec, const BagOptions& options);

}  // namespace pointwise_lio::sim
