// Test helper: builds sensor_msgs/PointCloud2 messages with any field layout, the way drivers lay
// them out (ouster_ros, velodyne XYZIRT, livox_ros_driver2, Hesai), and a synthetic sweep.
#pragma once

#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace pointwise_lio::ros1::test {

struct FieldSpec {
  std::string name;
  std::uint8_t datatype;
  std::uint32_t offset;
};

inline std::size_t sizeOf(std::uint8_t datatype) {
  static const std::size_t sizes[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  return datatype <= 8 ? sizes[datatype] : 4;
}

/// A point of a synthetic sweep; `values` holds one value per field, in field order.
using PointValues = std::vector<double>;

class CloudBuilder {
 public:
  CloudBuilder(std::vector<FieldSpec> fields, std::uint32_t point_step)
      : fields_(std::move(fields)), point_step_(point_step) {}

  sensor_msgs::PointCloud2 build(const std::vector<PointValues>& points, double stamp_s,
                                 std::uint32_t height = 1, bool big_endian = false,
                                 std::uint32_t row_padding = 0) const {
    sensor_msgs::PointCloud2 msg;
    msg.header.stamp.fromSec(stamp_s);
    msg.header.frame_id = "lidar";
    msg.height = height;
    msg.width = static_cast<std::uint32_t>(points.size() / height);
    msg.point_step = point_step_;
    msg.row_step = msg.width * point_step_ + row_padding;
    msg.is_bigendian = big_endian;
    msg.is_dense = false;
    for (const auto& f : fields_) {
      sensor_msgs::PointField field;
      field.name = f.name;
      field.datatype = f.datatype;
      field.offset = f.offset;
      field.count = 1;
      msg.fields.push_back(field);
    }
    msg.data.assign(static_cast<std::size_t>(msg.row_step) * height, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::size_t row = i / msg.width;
      const std::size_t col = i % msg.width;
      std::uint8_t* p = msg.data.data() + row * msg.row_step + col * point_step_;
      for (std::size_t k = 0; k < fields_.size() && k < points[i].size(); ++k) {
        write(p + fields_[k].offset, fields_[k].datatype, points[i][k], big_endian);
      }
    }
    return msg;
  }

 private:
  template <class T>
  static void store(std::uint8_t* p, double value, bool swap) {
    const T v = static_cast<T>(value);
    std::memcpy(p, &v, sizeof(T));
    if (swap) std::reverse(p, p + sizeof(T));
  }
  static void write(std::uint8_t* p, std::uint8_t datatype, double value, bool swap) {
    switch (datatype) {
      case 1: store<std::int8_t>(p, value, false); break;
      case 2: store<std::uint8_t>(p, value, false); break;
      case 3: store<std::int16_t>(p, value, swap); break;
      case 4: store<std::uint16_t>(p, value, swap); break;
      case 5: store<std::int32_t>(p, value, swap); break;
      case 6: store<std::uint32_t>(p, value, swap); break;
      case 7: store<float>(p, value, swap); break;
      case 8: store<double>(p, value, swap); break;
      default: break;
    }
  }
  std::vector<FieldSpec> fields_;
  std::uint32_t point_step_;
};

/// One sweep of a spinning LiDAR inside a 20 m box room: `rings` x `columns` returns, column c
/// at time c / columns * period, azimuth turning clockwise from +x. Each entry is
/// {x, y, z, relative time s, ring}.
struct SweepPoint {
  Eigen::Vector3f p;
  double t_rel = 0.0;
  int ring = 0;
};

inline std::vector<SweepPoint> makeSweep(int rings, int columns, double period_s) {
  std::vector<SweepPoint> sweep;
  for (int c = 0; c < columns; ++c) {
    const double azimuth = -2.0 * M_PI * c / columns;  // clockwise seen from above
    for (int r = 0; r < rings; ++r) {
      const double elevation = (-15.0 + 30.0 * r / std::max(1, rings - 1)) * M_PI / 180.0;
      const Eigen::Vector3d dir(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const double range = 10.0 / std::max(std::abs(dir.x()), std::abs(dir.y()));
      sweep.push_back({(dir * std::min(range, 30.0)).cast<float>(), period_s * c / columns, r});
    }
  }
  return sweep;
}

}  // namespace pointwise_lio::ros1::test
