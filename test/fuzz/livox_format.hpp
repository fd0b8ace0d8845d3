// Byte layout of a fuzz_livox input: u8 flags (bit 0: livox_ros_driver2, else livox_ros_driver;
// bits 1-3 adapter setup; bit 4 receive-time stamp override; bit 5 through a ShapeShifter, else
// CloudAdapter::convertLivox on the raw bytes), then the serialized CustomMsg exactly as it
// arrives on the wire (ROS 1 serialization; layout in pointwise_lio/ros/livox_custom_msg.hpp).
#pragma once

#include <ros/serialization.h>

#include <cstdint>
#include <vector>

namespace pointwise_lio::fuzz {

struct LivoxInput {
  bool driver2 = true;
  unsigned setup = 0;
  bool stamp_override = false;
  bool via_shape_shifter = false;
  const std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
};

inline LivoxInput decodeLivox(const std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kNoBytes = 0;
  LivoxInput in;
  in.bytes = &kNoBytes;  // never nullptr: a real receive buffer is never null
  if (size == 0) return in;
  const std::uint8_t flags = data[0];
  in.driver2 = flags & 1u;
  in.setup = (flags >> 1) & 7u;
  in.stamp_override = flags & 16u;
  in.via_shape_shifter = flags & 32u;
  in.bytes = data + 1;
  in.size = size - 1;
  return in;
}

template <class Msg>
std::vector<std::uint8_t> encodeLivox(const Msg& msg, std::uint8_t flags) {
  std::vector<std::uint8_t> bytes(1 + ros::serialization::serializationLength(msg), flags);
  ros::serialization::OStream out(bytes.data() + 1, static_cast<std::uint32_t>(bytes.size() - 1));
  ros::serialization::serialize(out, msg);
  return bytes;
}

}  // namespace pointwise_lio::fuzz
