// Compatibility shim for test/fuzz/fuzz_livox.cpp (owned by "sanitize"): the Livox CustomMsg
// parser is now parseCustomMsg() in include/pointwise_lio/ros/livox_custom_msg.hpp, the same
// Serializer the simulator writes with. Remove this file once the harness calls parseCustomMsg().
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace pointwise_lio::ros1::detail {

using LivoxPoint = livox2::CustomPoint;

struct LivoxScan {
  double header_stamp_s = 0.0;
  std::string frame_id;
  std::uint64_t timebase_ns = 0;
  std::uint32_t point_num = 0;  ///< as declared in the message
  std::vector<LivoxPoint> points;
};

/// parseCustomMsg() into the old struct.
inline std::string parseLivoxCustomMsg(const std::uint8_t* data, std::size_t size, LivoxScan& out) {
  livox2::CustomMsg msg;
  const std::string error = parseCustomMsg(data, size, msg);
  out = LivoxScan{};
  if (!error.empty()) return error;
  out.header_stamp_s = msg.header.stamp.toSec();
  out.frame_id = std::move(msg.header.frame_id);
  out.timebase_ns = msg.timebase;
  out.point_num = msg.point_num;
  out.points = std::move(msg.points);
  return "";
}

}  // namespace pointwise_lio::ros1::detail
