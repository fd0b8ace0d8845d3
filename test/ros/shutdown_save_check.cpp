// rostest checker (shutdown_save.test): the standalone node runs with node/output_dir set while
// rosbag plays the synthetic recording; the checker sends it SIGTERM (found through its ROS slave
// API getPid) and expects map.pcd and trajectory.tum in output_dir, complete and valid.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <signal.h>
#include <xmlrpcpp/XmlRpc.h>

#include <atomic>
#include <cstdio>

#include "test_helpers.hpp"

namespace {

using pointwise_lio::test::waitFor;

// The process id of a ROS node, asked through its slave API.
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, true)) return -1;
  std::string uri = static_cast<std::string>(payload);
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(uri, host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue call_args, call_result;
  call_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", call_args, call_result) || call_result.size() < 3) return -1;
  return static_cast<int>(call_result[2]);
}

TEST(ShutdownSave, SigtermWritesMapAndTrajectory) {
  ros::NodeHandle nh, pnh("~");
  std::string node, output_dir;
  pnh.param<std::string>("node", node, "/pointwise_lio");
  pnh.param<std::string>("output_dir", output_dir, "/tmp/pwlio_shutdown_save");
  const std::string map_path = output_dir + "/map.pcd";
  const std::string trajectory_path = output_dir + "/trajectory.tum";
  std::remove(map_path.c_str());
  std::remove(trajectory_path.c_str());

  std::atomic<std::size_t> odometry{0};
  ros::Subscriber sub = nh.subscribe<nav_msgs::Odometry>(
      node + "/odometry", 1000, [&](const nav_msgs::Odometry::ConstPtr&) { ++odometry; });
  ASSERT_TRUE(waitFor([&] { return odometry > 600; }, 60.0))
      << "only " << odometry << " odometry messages";

  const int pid = nodePid(node);
  ASSERT_GT(pid, 0) << "no pid for " << node;
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  EXPECT_TRUE(waitFor([&] { return kill(pid, 0) != 0; }, 20.0)) << "node did not exit";

  const auto pcd = pointwise_lio::test::readPcd(map_path);
  EXPECT_TRUE(pcd.ok) << pcd.error;
  EXPECT_GT(pcd.points, 1000);
  std::string error;
  const auto poses = pointwise_lio::test::readTum(trajectory_path, error);
  EXPECT_TRUE(error.empty()) << error;
  std::printf("on SIGTERM after %zu odometry messages: %ld map points, %zu poses saved\n",
              odometry.load(), pcd.points, poses.size());
  EXPECT_GE(poses.size(), odometry.load());
}

}  // namespace

int main(int argc, char** argv) {
  return pointwise_lio::test::runRosTests(argc, argv, "shutdown_save_test", 1);
}
