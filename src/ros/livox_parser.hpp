// Internal: bounds-checked parsing of serialized livox_ros_driver(2)/CustomMsg bytes (both
// drivers share the layout documented in include/pointwise_lio/ros/livox_custom_msg.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pointwise_lio::ros1::detail {

struct LivoxPoint {
  std::uint32_t offset_time = 0;  ///< ns after timebase
  float x = 0.0f, y = 0.0f, z = 0.0f;
  std::uint8_t reflectivity = 0, tag = 0, line = 0;
};

struct LivoxScan {
  double header_stamp_s = 0.0;
  std::string frame_id;
  std::uint64_t timebase_ns = 0;
  std::uint32_t point_num = 0;  ///< as declared in the message
  std::vector<LivoxPoint> points;
};

/// Returns "" or what is wrong with the bytes (truncated, trailing data, absurd counts).
std::string parseLivoxCustomMsg(const std::uint8_t* data, std::size_t size, LivoxScan& out);

}  // namespace pointwise_lio::ros1::detail
