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

/// The Velodyne field set asked for ("default": xyzirt).
std::string velodyneFields(const BagOptions& o) {
  return o.cloud_fields == "default" ? "xyzirt" : o.cloud_fields;
}

std::string velodyneLayout(const std::string& fields) {
  if (fields == "xyzirt") {
    return "velodyne_pointcloud XYZIRT: packed x y z intensity float32, ring uint16 @16, time "
           "float32 @18 (s after stamp); point_step 22";
  }
  if (fields == "xyzir") {
    return "velodyne_pointcloud XYZIR: packed x y z intensity float32, ring uint16 @16; "
           "point_step 18";
  }
  if (fields == "xyzi") {
    return "pcl::PointXYZI: x y z float32 @0/4/8, intensity float32 @16; point_step 32";
  }
  return "pcl::PointXYZ: x y z float32 @0/4/8; point_step 16";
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
    const std::string fields = velodyneFields(o);
    d.time_field = fields == "xyzirt" ? "time" : "none";
    d.cloud_layout = velodyneLayout(fields);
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

void writeScan(rosbag::Bag& bag, const ScanView& v, const BagDescription& d,
               const BagOptions& o, const ros::Time& when) {
  const std::string& topic = v.lidar.lidar_topic;
  const std::string& family = v.lidar.family;
  if (family == "ouster") {
    bag.write(topic, when, ousterCloud(v));
  } else if (family == "velodyne") {
    bag.write(topic, when, velodyneCloud(v, velodyneFields(o)));
  } else if (family == "hesai") {
    bag.write(topic, when, hesaiCloud(v));
  } else if (d.cloud_message_type == "livox_ros_driver/CustomMsg") {
    bag.write(topic, when, livoxCustomMsg<ros1::livox1::CustomMsg>(v));
  } else if (d.cloud_message_type == "livox_ros_driver2/CustomMsg") {
    bag.write(topic, when, livoxCustomMsg<ros1::livox2::CustomMsg>(v));
  } else {
    bag.write(topic, when, livoxCloud(v));
  }
}

}  // namespace

namespace {

/// Adds the wall time of its scope to `total`.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

BagWriter::BagWriter(const std::string& path, const Recording& rec, const BagOptions& options)
    : path_(path), options_(options) {
  ScopedTimer timer(busy_s_);
  if (options.livox_custom_msg && rec.lidar.family != "livox") {
    throw std::invalid_argument("livox_custom_msg: only for Livox models");
  }
  if (options.livox_driver != 0 && options.livox_driver != 1 && options.livox_driver != 2) {
    throw std::invalid_argument("livox_driver: 1 or 2");
  }
  const std::string& fields = options.cloud_fields;
  if (fields != "default" && rec.lidar.family != "velodyne") {
    throw std::invalid_argument("cloud_fields: only Velodyne clouds take xyzirt, xyzir, xyzi or "
                                "xyz (got '" + fields + "' for " + rec.lidar.name + ")");
  }
  if (fields != "default" && fields != "xyzirt" && fields != "xyzir" && fields != "xyzi" &&
      fields != "xyz") {
    throw std::invalid_argument("cloud_fields: xyzirt, xyzir, xyzi or xyz (got '" + fields +
                                "')");
  }
  description_ = describe(rec, options);
  bag_.setCompression(compressionType(options.compression));
  bag_.open(path, rosbag::bagmode::Write);
}

void BagWriter::writeGps(const GpsSample& fix) {
  const auto seq = static_cast<std::uint32_t>(next_gps_++);
  bag_.write(kGpsTopic, ros::Time(fix.t), gpsMessage(fix, seq));
}

void BagWriter::writeImuUntil(const Recording& rec, double t) {
  while (next_imu_ < rec.imu.size() && rec.imu[next_imu_].t <= t) {
    // A fix goes before the first IMU sample that is not earlier than it.
    while (next_gps_ < rec.gps.size() && rec.gps[next_gps_].t <= rec.imu[next_imu_].t) {
      writeGps(rec.gps[next_gps_]);
    }
    const auto seq = static_cast<std::uint32_t>(next_imu_);
    bag_.write(rec.lidar.imu_topic, ros::Time(rec.imu[next_imu_].t),
               imuMessage(rec, next_imu_, seq));
    ++next_imu_;
  }
}

void BagWriter::writeScanMessage(const Recording& rec, const core::Scan& scan,
                                 const ScanChannels& channels) {
  // Record time: when the sweep ends, on the IMU clock.
  const double done = scan.stamp - rec.config.lidar_time_offset_s + rec.scan_period_s;
  const ScanView view{scan, channels, rec.lidar, rec.scan_period_s, scan_seq_++};
  writeScan(bag_, view, description_, options_, ros::Time(done));
}

void BagWriter::addScan(const Recording& rec, const core::Scan& scan,
                        const ScanChannels& channels) {
  ScopedTimer timer(busy_s_);
  writeImuUntil(rec, scan.stamp - rec.config.lidar_time_offset_s + rec.scan_period_s);
  writeScanMessage(rec, scan, channels);
}

BagDescription BagWriter::described() {
  description_.write_time_s = busy_s_;
  description_.bag_size_mb = static_cast<double>(std::filesystem::file_size(path_)) / 1e6;
  return description_;
}

BagDescription BagWriter::finish(const Recording& rec) {
  {
    ScopedTimer timer(busy_s_);
    writeImuUntil(rec, 1e300);
    while (next_gps_ < rec.gps.size()) writeGps(rec.gps[next_gps_]);
    bag_.close();
  }
  return described();
}

void BagWriter::writePendingImuUntil(const Recording& header, double t) {
  while (!pending_imu_.empty() && pending_imu_.front().t <= t) {
    while (!pending_gps_.empty() && pending_gps_.front().t <= pending_imu_.front().t) {
      writeGps(pending_gps_.front());
      pending_gps_.pop_front();
    }
    const auto seq = static_cast<std::uint32_t>(next_imu_++);
    const core::ImuSample& s = pending_imu_.front();
    bag_.write(header.lidar.imu_topic, ros::Time(s.t), imuMessage(header, s, seq));
    pending_imu_.pop_front();
  }
}

void BagWriter::addImu(const Recording&, const core::ImuSample& sample) {
  pending_imu_.push_back(sample);
}

void BagWriter::addGps(const Recording&, const GpsSample& fix) { pending_gps_.push_back(fix); }

void BagWriter::addStreamedScan(const Recording& header, const core::Scan& scan,
                                const ScanChannels& channels) {
  ScopedTimer timer(busy_s_);
  writePendingImuUntil(header,
                       scan.stamp - header.config.lidar_time_offset_s + header.scan_period_s);
  writeScanMessage(header, scan, channels);
}

BagDescription BagWriter::finishStreamed(const Recording& header) {
  {
    ScopedTimer timer(busy_s_);
    writePendingImuUntil(header, 1e300);
    for (; !pending_gps_.empty(); pending_gps_.pop_front()) writeGps(pending_gps_.front());
    bag_.close();
  }
  return described();
}

BagDescription describeBag(const Recording& rec, const BagOptions& options) {
  return describe(rec, options);
}

BagDescription writeBag(const std::string& path, const Recording& rec, const BagOptions& options) {
  BagWriter writer(path, rec, options);
  for (size_t k = 0; k < rec.scans.size(); ++k) {
    writer.addScan(rec, rec.scans[k], rec.channels[k]);
  }
  return writer.finish(rec);
}

}  // namespace pointwise_lio::sim
