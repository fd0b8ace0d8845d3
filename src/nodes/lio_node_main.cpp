// Standalone node: the same LioNode the nodelet runs. SIGINT and SIGTERM request a ROS shutdown;
// LioNode's destructor then saves map and trajectory (node/output_dir) before the process exits.
#include <ros/ros.h>

#include <csignal>

#include "pointwise_lio/ros/lio_node.hpp"

namespace {
void requestShutdown(int /*signal*/) { ros::requestShutdown(); }
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "pointwise_lio", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, requestShutdown);
  std::signal(SIGTERM, requestShutdown);
  pointwise_lio::ros1::LioNode node(ros::NodeHandle(), ros::NodeHandle("~"));
  if (!node.ok()) return 1;
  ros::spin();
  return 0;
}
