// Internal: checked access to the fields of a sensor_msgs/PointCloud2. parseCloudLayout()
// verifies sizes, offsets and datatypes once per message, so the readers never leave the buffer.
#pragma once

#include <sensor_msgs/PointCloud2.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pointwise_lio::ros1::detail {

/// One scalar field of a point: reads its first element as double, in host byte order.
struct FieldReader {
  bool present = false;
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  bool swap_bytes = false;  ///< message is big-endian on a little-endian host (or vice versa)

  double read(const std::uint8_t* point) const;
};

/// Name and size of a PointCloud2 datatype ("float32", 4); size 0 for unknown codes.
const char* datatypeName(std::uint8_t datatype);
std::size_t datatypeSize(std::uint8_t datatype);

struct CloudLayout {
  FieldReader x, y, z;
  FieldReader intensity;  ///< intensity, else reflectivity; may be absent
  FieldReader ring;       ///< ring / line / channel; may be absent
  FieldReader time;       ///< the per-point time field; may be absent
  std::size_t num_points = 0;
  std::size_t width = 0;
  std::size_t height = 0;
  std::size_t point_step = 0;
  std::size_t row_step = 0;
  std::string signature;  ///< field names, types and offsets: a layout change re-detects times
  std::string fields_text;  ///< "x:float32@0 y:float32@4 ..." for messages

  const std::uint8_t* point(const sensor_msgs::PointCloud2& msg, std::size_t index) const {
    return msg.data.data() + (index / width) * row_step + (index % width) * point_step;
  }
};

/// Checks the message and fills `layout`. time_field: "auto" (first of t, time, timestamp,
/// offset_time, time_stamp), "none" or a field name (must exist). Returns "" or the error.
std::string parseCloudLayout(const sensor_msgs::PointCloud2& msg, const std::string& time_field,
                             CloudLayout& layout);

}  // namespace pointwise_lio::ros1::detail
