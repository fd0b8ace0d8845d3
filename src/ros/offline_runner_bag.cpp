// OfflineRunner's look at the bag: the topics it needs (a missing one named with the bag's
// topics), T_imu_lidar from its /tf_static, and its NavSatFix messages for the back-end.
#include <sensor_msgs/NavSatFix.h>

#include <cmath>
#include <iostream>

#include "offline_runner_impl.hpp"
#include "pointwise_lio/ros/extrinsic_tf.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string topicList(const std::map<std::string, std::string>& topics) {
  std::string text;
  for (const auto& [topic, type] : topics) text += "\n  " + topic + " [" + type + "]";
  return text.empty() ? " (none)" : text;
}

}  // namespace

void OfflineRunner::Impl::checkTopics(rosbag::Bag& bag) {
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) bag_topics[c->topic] = c->datatype;
  using TypeCheck = bool (*)(const std::string&);
  auto require = [&](const std::string& param, const std::string& topic, TypeCheck ok,
                     const char* expected) {
    const auto it = bag_topics.find(topic);
    if (it != bag_topics.end() && ok(it->second)) return;
    std::string suggestion;
    for (const auto& [name, type] : bag_topics) {
      if (ok(type)) suggestion = " (e.g. --set " + param + "=" + name + ")";
    }
    const std::string what = it == bag_topics.end() ? "is not in the bag"
                                                    : "carries " + it->second + ", not " + expected;
    throw std::runtime_error(param + " '" + topic + "' " + what + "; set " + param + suggestion +
                             ". Topics in " + options.bag_path + ":" + topicList(bag_topics));
  };
  require(
      "imu_topic", input.imu_topic,
      [](const std::string& type) { return type == "sensor_msgs/Imu"; }, "sensor_msgs/Imu");
  require("lidar_topic", input.lidar_topic, &CloudAdapter::isSupportedDatatype,
          "sensor_msgs/PointCloud2 or a Livox CustomMsg");
  if (gpsOn()) {  // backend/gps/enable: the fixes must be there
    require(
        "node/gps_topic", node.gps_topic,
        [](const std::string& type) { return type == "sensor_msgs/NavSatFix"; },
        "sensor_msgs/NavSatFix");
  }
}

// lidar/extrinsic_from_tf: T_imu_lidar = node/imu_frame <- node/lidar_frame from the bag's
// /tf_static, as the node reads it from the live /tf_static.
void OfflineRunner::Impl::extrinsicFromBag(rosbag::Bag& bag) {
  tf2::BufferCore buffer;
  const std::size_t transforms = loadStaticTf(bag, buffer);
  const ExtrinsicLookup lookup = lookupExtrinsic(buffer, node.imu_frame, node.lidar_frame);
  if (!lookup.ok) {
    throw std::runtime_error(
        "lidar/extrinsic_from_tf is set but " + options.bag_path + " (" +
        std::to_string(transforms) + " transforms on /tf_static) has no " + node.imu_frame +
        " <- " + node.lidar_frame + ": " + lookup.error +
        "; set node/imu_frame and node/lidar_frame to its frames, or give lidar/extrinsic_* "
        "with lidar/extrinsic_from_tf=false");
  }
  setExtrinsic(pipeline_config.lidar, lookup.T_imu_lidar);
  if (!options.quiet) {
    std::cerr << "T_imu_lidar from /tf_static " << node.imu_frame << " <- " << node.lidar_frame
              << ": " << describeTransform(lookup.T_imu_lidar) << "\n";
  }
}

void OfflineRunner::Impl::onGps(const rosbag::MessageInstance& m) {
  sensor_msgs::NavSatFix::ConstPtr msg;
  try {
    msg = m.instantiate<sensor_msgs::NavSatFix>();
  } catch (const std::exception& e) {
    note("cannot read a message on " + m.getTopic() + ": " + e.what());
  }
  if (!msg) return;
  const double override_s = input.time_source == "receive" ? m.getTime().toSec() : std::nan("");
  const std::string error = backend_run->addGps(*msg, override_s);
  if (!error.empty()) note("GPS fix on " + node.gps_topic + " refused: " + error);
}

}  // namespace pointwise_lio::ros1
