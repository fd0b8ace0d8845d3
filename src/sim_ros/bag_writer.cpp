// Bag writer: messages merged by record time (IMU: its stamp; a scan: when its sweep ends).
#include "bag_writer.hpp"

#include <rosbag/bag.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "cloud_messages.hpp"

namespace pointwise_lio::sim {
namespace {

rosbag::compression::CompressionType compressionType(const std::string& name) {
  if (name == "none") return rosbag::compression::Uncompressed;
  if (name == "bz2") return rosbag::compression::BZ2;
  if (name == "lz4") return rosbag::compression::LZ4;
  throw std::invalid_argument("compression: none, bz2 or lz4 (got '" + name + "')");
}

BagDescription describe(const Recording& rec, const BagOptions& o) {
  BagDescription d;
  d.compression = o.compression;
  const std::string& family = rec.lidar.family;
  if (family == "ouster") {
    d.cloud_layout = "ouster_ros: organised, point_step 48: x y z float32 @0/4/8, intensity "
                     "float32 @16, t uint32 @20 (ns after stamp), reflectivity uint16 @24, ring "
                     "uint16 @26, ambient uint16 @28, range uint32 @32 (mm)";
  } else if (family == "velodyne") {
    d.time_field = o.time_field ? "time" : "none";
    d.cloud_layout = std::string("velodyne_pointcloud ") + (o.time_field ? "XYZIRT" : "XYZIR") +
                     ": packed x y z intensity float32, ring uint16 @16" +
                     (o.time_field ? ", time float32 @18 (s after stamp); point_step 22"
                                   : "; point_step 18");
  } else if (family == "hesai") {
    d.time_field = "timestamp";
    d.cloud_layout = "HesaiLidar_General_ROS: x y z float32 @0/4/8, intensity float32 @16, "
                     "timestamp float64 @24 (absolute s), ring uint16 @32; point_step 48";
  } else if (o.livox_custom_msg) {
    const int driver = o.livox_driver != 0 ? o.livox_driver : (rec.lidar.rings == 6 ? 1 : 2);
    d.cloud_message_type =
        driver == 1 ? "livox_ros_driver/CustomMsg" : "livox_ros_driver2/CustomMsg";
    d.time_field = "offset_time";
    d.cloud_layout = "Livox CustomMsg: timebase uint64 ns (first point), points with "
                     "offset_time uint32 ns, x y z float32, reflectivity tag line uint8";
  } else {
    d.time_field = "timestamp";
    d.cloud_layout = "livox_ros_driver2 PointCloud2: packed x y z intensity float32, tag uint8 "
                     "@16, line uint8 @17, timestamp float64 @18 (absolute ns); point_step 26";
  }
  return d;
}

void writeScan(rosbag::Bag& bag, const Recording& rec, size_t k, const BagDescription& d,
               const BagOptions& o, const ros::Time& when) {
  const std::string& topic = rec.lidar.lidar_topic;
  const std::string& family = rec.lidar.family;
  if (family == "ouster") {
    bag.write(topic, when, ousterCloud(rec, k));
  } else if (family == "velodyne") {
    bag.write(topic, when, velodyneCloud(rec, k, o.time_field));
  } else if (family == "hesai") {
    bag.write(topic, when, hesaiCloud(rec, k));
  } else if (d.cloud_message_type == "livox_ros_driver/CustomMsg") {
    bag.write(topic, when, livoxCustomMsg<ros1::livox1::CustomMsg>(rec, k));
  } else if (d.cloud_message_type == "livox_ros_driver2/CustomMsg") {
    bag.write(topic, when, livoxCustomMsg<ros1::livox2::CustomMsg>(rec, k));
  } else {
    bag.write(topic, when, livoxCloud(rec, k));
  }
}

}  // namespace

BagDescription writeBag(const std::string& path, const Recording& rec, const BagOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.livox_custom_msg && rec.lidar.family != "livox") {
    throw std::invalid_argument("livox_custom_msg: only for Livox models");
  }
  if (options.livox_driver != 0 && options.livox_driver != 1 && options.livox_driver != 2) {
    throw std::invalid_argument("livox_driver: 1 or 2");
  }
  if (!options.time_field && rec.lidar.family != "velodyne") {
    throw std::invalid_argument("time_field: only Velodyne clouds can omit it");
  }
  BagDescription d = describe(rec, options);
  rosbag::Bag bag;
  bag.setCompression(compressionType(options.compression));
  bag.open(path, rosbag::bagmode::Write);
  // Record time: IMU at its stamp, a scan when its sweep ends (both on the IMU clock).
  size_t i = 0, k = 0;
  std::uint32_t imu_seq = 0;
  while (i < rec.imu.size() || k < rec.scans.size()) {
    const double scan_done = k < rec.scans.size()
                                 ? rec.scans[k].stamp - rec.config.lidar_time_offset_s +
                                       rec.scan_period_s
                                 : 1e300;
    if (i < rec.imu.size() && rec.imu[i].t <= scan_done) {
      bag.write(rec.lidar.imu_topic, ros::Time(rec.imu[i].t), imuMessage(rec, i, imu_seq++));
      ++i;
    } else {
      writeScan(bag, rec, k, d, options, ros::Time(scan_done));
      ++k;
    }
  }
  bag.close();
  d.write_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  d.bag_size_mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  return d;
}

}  // namespace pointwise_lio::sim
