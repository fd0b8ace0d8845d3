// Driver message layouts for simulated scans.
#include "cloud_messages.hpp"

#include <cmath>
#include <cstring>

namespace pointwise_lio::sim {
namespace {

using sensor_msgs::PointField;

/// Fills a PointCloud2 field by field at given offsets (little-endian, as on the drivers' PCs).
class CloudWriter {
 public:
  CloudWriter(sensor_msgs::PointCloud2& cloud, std::uint32_t point_step) : cloud_(cloud) {
    cloud_.point_step = point_step;
    cloud_.is_bigendian = false;
    cloud_.is_dense = true;
  }
  void field(const char* name, std::uint32_t offset, std::uint8_t type) {
    PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    cloud_.fields.push_back(f);
  }
  void resize(std::uint32_t height, std::uint32_t width) {
    cloud_.height = height;
    cloud_.width = width;
    cloud_.row_step = width * cloud_.point_step;
    cloud_.data.assign(static_cast<size_t>(cloud_.row_step) * height, 0);
  }
  template <class T>
  void set(size_t point, std::uint32_t offset, T value) {
    std::memcpy(&cloud_.data[point * cloud_.point_step + offset], &value, sizeof(T));
  }
  void xyz(size_t point, const Eigen::Vector3f& p) {
    set(point, 0, p.x());
    set(point, 4, p.y());
    set(point, 8, p.z());
  }

 private:
  sensor_msgs::PointCloud2& cloud_;
};

std_msgs::Header header(double stamp, const std::string& frame, std::uint32_t seq) {
  std_msgs::Header h;
  h.stamp = ros::Time(stamp);
  h.frame_id = frame;
  h.seq = seq;
  return h;
}

std::uint64_t toNs(double t) { return static_cast<std::uint64_t>(std::llround(t * 1e9)); }

}  // namespace

sensor_msgs::PointCloud2 ousterCloud(const ScanView& v) {
  const core::Scan& s = v.scan;
  const ScanChannels& ch = v.channels;
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header(s.stamp, v.lidar.lidar_frame, v.seq);
  CloudWriter w(cloud, 48);
  w.field("x", 0, PointField::FLOAT32);
  w.field("y", 4, PointField::FLOAT32);
  w.field("z", 8, PointField::FLOAT32);
  w.field("intensity", 16, PointField::FLOAT32);
  w.field("t", 20, PointField::UINT32);
  w.field("reflectivity", 24, PointField::UINT16);
  w.field("ring", 26, PointField::UINT16);
  w.field("ambient", 28, PointField::UINT16);
  w.field("range", 32, PointField::UINT32);
  const int cols = v.lidar.columns, rows = v.lidar.rings;
  w.resize(rows, cols);
  // Every cell carries its column time and ring, returns or not (as the driver does).
  const double column_period = v.scan_period_s / cols;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const size_t cell = static_cast<size_t>(r) * cols + c;
      w.set(cell, 20, static_cast<std::uint32_t>(std::llround(c * column_period * 1e9)));
      w.set(cell, 26, static_cast<std::uint16_t>(r));
    }
  }
  for (size_t i = 0; i < s.points.size(); ++i) {
    const core::TimedPoint& p = s.points[i];
    const size_t cell = static_cast<size_t>(ch.ring[i]) * cols + ch.column[i];
    w.xyz(cell, p.p_lidar);
    w.set(cell, 16, p.intensity);
    w.set(cell, 20, static_cast<std::uint32_t>(toNs(p.t) - toNs(s.stamp)));
    w.set(cell, 24, static_cast<std::uint16_t>(ch.reflectivity[i]));
    w.set(cell, 28, static_cast<std::uint16_t>(20 + (cell * 7919) % 60));
    w.set(cell, 32, static_cast<std::uint32_t>(std::lround(p.p_lidar.norm() * 1000.0f)));
  }
  return cloud;
}

sensor_msgs::PointCloud2 velodyneCloud(const ScanView& v, const std::string& fields) {
  const core::Scan& s = v.scan;
  const ScanChannels& ch = v.channels;
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header(s.stamp, v.lidar.lidar_frame, v.seq);
  const bool pcl_xyz = fields == "xyz", pcl_xyzi = fields == "xyzi";
  const bool ring = fields == "xyzir" || fields == "xyzirt", time = fields == "xyzirt";
  const std::uint32_t step = pcl_xyz ? 16 : pcl_xyzi ? 32 : time ? 22 : 18;
  const std::uint32_t intensity_offset = pcl_xyzi ? 16 : 12;
  CloudWriter w(cloud, step);
  w.field("x", 0, PointField::FLOAT32);
  w.field("y", 4, PointField::FLOAT32);
  w.field("z", 8, PointField::FLOAT32);
  if (!pcl_xyz) w.field("intensity", intensity_offset, PointField::FLOAT32);
  if (ring) w.field("ring", 16, PointField::UINT16);
  if (time) w.field("time", 18, PointField::FLOAT32);
  w.resize(1, static_cast<std::uint32_t>(s.points.size()));
  for (size_t i = 0; i < s.points.size(); ++i) {
    w.xyz(i, s.points[i].p_lidar);
    if (!pcl_xyz) w.set(i, intensity_offset, static_cast<float>(ch.reflectivity[i]));
    if (ring) w.set(i, 16, ch.ring[i]);
    if (time) w.set(i, 18, static_cast<float>(s.points[i].t - s.stamp));
  }
  return cloud;
}

sensor_msgs::PointCloud2 livoxCloud(const ScanView& v) {
  const core::Scan& s = v.scan;
  const ScanChannels& ch = v.channels;
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header(s.stamp, v.lidar.lidar_frame, v.seq);
  CloudWriter w(cloud, 26);
  w.field("x", 0, PointField::FLOAT32);
  w.field("y", 4, PointField::FLOAT32);
  w.field("z", 8, PointField::FLOAT32);
  w.field("intensity", 12, PointField::FLOAT32);
  w.field("tag", 16, PointField::UINT8);
  w.field("line", 17, PointField::UINT8);
  w.field("timestamp", 18, PointField::FLOAT64);
  w.resize(1, static_cast<std::uint32_t>(s.points.size()));
  for (size_t i = 0; i < s.points.size(); ++i) {
    w.xyz(i, s.points[i].p_lidar);
    w.set(i, 12, static_cast<float>(ch.reflectivity[i]));
    w.set(i, 16, static_cast<std::uint8_t>(0x10));  // first return, no noise flags
    w.set(i, 17, static_cast<std::uint8_t>(ch.ring[i]));
    w.set(i, 18, static_cast<double>(toNs(s.points[i].t)));
  }
  return cloud;
}

sensor_msgs::PointCloud2 hesaiCloud(const ScanView& v) {
  const core::Scan& s = v.scan;
  const ScanChannels& ch = v.channels;
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header(s.stamp, v.lidar.lidar_frame, v.seq);
  CloudWriter w(cloud, 48);
  w.field("x", 0, PointField::FLOAT32);
  w.field("y", 4, PointField::FLOAT32);
  w.field("z", 8, PointField::FLOAT32);
  w.field("intensity", 16, PointField::FLOAT32);
  w.field("timestamp", 24, PointField::FLOAT64);
  w.field("ring", 32, PointField::UINT16);
  w.resize(1, static_cast<std::uint32_t>(s.points.size()));
  for (size_t i = 0; i < s.points.size(); ++i) {
    w.xyz(i, s.points[i].p_lidar);
    w.set(i, 16, static_cast<float>(ch.reflectivity[i]));
    w.set(i, 24, s.points[i].t);
    w.set(i, 32, ch.ring[i]);
  }
  return cloud;
}

template <class Msg>
Msg livoxCustomMsg(const ScanView& v) {
  const core::Scan& s = v.scan;
  const ScanChannels& ch = v.channels;
  Msg msg;
  const double first = s.points.empty() ? s.stamp : s.points.front().t;
  msg.header = header(first, v.lidar.lidar_frame, v.seq);
  msg.timebase = toNs(first);
  msg.point_num = static_cast<std::uint32_t>(s.points.size());
  msg.points.resize(s.points.size());
  for (size_t i = 0; i < s.points.size(); ++i) {
    auto& p = msg.points[i];
    p.offset_time = static_cast<std::uint32_t>(toNs(s.points[i].t) - msg.timebase);
    p.x = s.points[i].p_lidar.x();
    p.y = s.points[i].p_lidar.y();
    p.z = s.points[i].p_lidar.z();
    p.reflectivity = ch.reflectivity[i];
    p.tag = 0x10;
    p.line = static_cast<std::uint8_t>(ch.ring[i]);
  }
  return msg;
}

template ros1::livox1::CustomMsg livoxCustomMsg<ros1::livox1::CustomMsg>(const ScanView&);
template ros1::livox2::CustomMsg livoxCustomMsg<ros1::livox2::CustomMsg>(const ScanView&);

sensor_msgs::Imu imuMessage(const Recording& rec, size_t index, std::uint32_t seq) {
  return imuMessage(rec, rec.imu[index], seq);
}

sensor_msgs::Imu imuMessage(const Recording& rec, const core::ImuSample& s, std::uint32_t seq) {
  sensor_msgs::Imu msg;
  msg.header = header(s.t, rec.lidar.imu_frame, seq);
  msg.orientation.w = 1.0;
  msg.orientation_covariance[0] = -1.0;  // no orientation
  msg.angular_velocity.x = s.gyro_imu.x();
  msg.angular_velocity.y = s.gyro_imu.y();
  msg.angular_velocity.z = s.gyro_imu.z();
  msg.linear_acceleration.x = s.accel_imu.x();
  msg.linear_acceleration.y = s.accel_imu.y();
  msg.linear_acceleration.z = s.accel_imu.z();
  // Covariances stay zero: "unknown" (REP 145), the noise is the recording's truth.
  return msg;
}

sensor_msgs::NavSatFix gpsMessage(const GpsSample& fix, std::uint32_t seq) {
  sensor_msgs::NavSatFix msg;
  msg.header = header(fix.t, kGpsFrame, seq);
  msg.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  msg.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  msg.latitude = fix.latitude_deg;
  msg.longitude = fix.longitude_deg;
  msg.altitude = fix.altitude_m;
  for (int r = 0; r < 3; ++r) {  // ENU, row-major, as NavSatFix defines it
    for (int c = 0; c < 3; ++c) msg.position_covariance[3 * r + c] = fix.covariance_enu(r, c);
  }
  msg.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  return msg;
}

}  // namespace pointwise_lio::sim
