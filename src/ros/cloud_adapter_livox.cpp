// CloudAdapter for Livox CustomMsg (serialized bytes) and for topic_tools::ShapeShifter, which
// lets one subscriber take PointCloud2 and both Livox CustomMsg types on the same topic.
#include <ros/serialization.h>

#include <algorithm>
#include <cmath>

#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace pointwise_lio::ros1 {

CloudResult CloudAdapter::convertLivox(const std::uint8_t* data, std::size_t size,
                                       const std::string& datatype, double stamp_override_s) {
  CloudResult result;
  livox2::CustomMsg livox;  // both drivers share the layout
  result.error = parseCustomMsg(data, size, livox);
  if (!result.error.empty()) return result;
  result.points_in = livox.points.size();
  if (livox.points.empty()) {
    result.error = "empty Livox CustomMsg (0 points)";
    return result;
  }
  if (livox.point_num != livox.points.size()) {
    result.warnings.push_back("Livox CustomMsg point_num " + std::to_string(livox.point_num) +
                              " differs from its " + std::to_string(livox.points.size()) +
                              " points");
  }
  const double header_s = livox.header.stamp.toSec();
  const double stamp = std::isfinite(stamp_override_s) ? stamp_override_s : header_s;
  result.scan.stamp = stamp;
  result.frame_id = livox.header.frame_id;
  // Point time = timebase + offset_time; a driver leaving timebase 0 gets the header stamp.
  // With a stamp override (arrival time) and cloud/stamp: end, the last point gets the stamp.
  double base = (livox.timebase > 0 ? 1e-9 * livox.timebase : header_s) +
                (stamp - header_s);
  if (std::isfinite(stamp_override_s) && config_.stamp == "end") {
    std::uint32_t last = 0;
    for (const auto& p : livox.points) last = std::max(last, p.offset_time);
    base = stamp - 1e-9 * last;
  }
  if (livox.timebase > 0 && std::abs(1e-9 * livox.timebase - header_s) > 1.0) {
    result.warnings.push_back("Livox timebase is " +
                              std::to_string(1e-9 * livox.timebase - header_s) +
                              " s away from the header stamp");
  }
  result.scan.points.reserve(livox.points.size());
  for (const auto& p : livox.points) {
    const Eigen::Vector3f xyz(p.x, p.y, p.z);
    if (!xyz.allFinite() || xyz.squaredNorm() <= 1e-12f) {
      ++result.dropped_invalid;
      continue;
    }
    core::TimedPoint point;
    point.t = base + 1e-9 * p.offset_time;
    point.p_lidar = xyz;
    point.intensity = p.reflectivity;
    result.scan.points.push_back(point);
  }
  if (result.scan.points.empty()) {
    result.error = "all " + std::to_string(result.points_in) + " points are NaN, Inf or zero";
    return result;
  }
  auto& d = result.decision;
  d.mode = CloudTimeDecision::Mode::kField;
  d.field = "timebase + offset_time";
  d.datatype = "uint64 + uint32";
  d.unit = "ns";
  d.absolute = true;
  d.layout = datatype;
  filterAndFinish(result);
  return result;
}

CloudResult CloudAdapter::convert(const topic_tools::ShapeShifter& msg, double stamp_override_s) {
  const std::string& type = msg.getDataType();
  try {
    if (type == "sensor_msgs/PointCloud2") {
      return convert(*msg.instantiate<sensor_msgs::PointCloud2>(), stamp_override_s);
    }
    if (isLivoxDatatype(type)) {
      std::vector<std::uint8_t> bytes(msg.size());
      ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
      msg.write(stream);
      return convertLivox(bytes.data(), bytes.size(), type, stamp_override_s);
    }
  } catch (const std::exception& e) {
    CloudResult result;
    result.error = "cannot deserialize " + type + ": " + e.what();
    return result;
  }
  CloudResult result;
  result.error = "unsupported message type '" + type +
                 "' on the LiDAR topic (expected sensor_msgs/PointCloud2, "
                 "livox_ros_driver/CustomMsg or livox_ros_driver2/CustomMsg)";
  return result;
}

}  // namespace pointwise_lio::ros1
