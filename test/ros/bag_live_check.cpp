// rostest checker (bag_live.test): the live path of one bag regression case. roslaunch starts
// the node with the setup's config and the user's keys, rosbag play --clock plays the case's
// recording; the odometry the node publishes is scored against the recording's ground truth
// like the offline runs of the suite (test/regression/bags/trajectory_score.hpp) and held to
// the offline figures of the same case and seed in test/regression/baseline.yaml.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "test_helpers.hpp"
#include "trajectory_score.hpp"

namespace {

namespace reg = pointwise_lio::regression;

/// The offline figures of one seed of a case: per_seed[i] of each figure in baseline.yaml.
struct OfflineFigures {
  double ate_m = 0.0, end_drift_m = 0.0, rotation_deg = 0.0, poses = 0.0;
};

OfflineFigures offlineFigures(const std::string& baseline, const std::string& name, int seed) {
  const YAML::Node c = YAML::LoadFile(baseline)["simulated"][name];
  if (!c) throw std::runtime_error("no case " + name + " in " + baseline);
  const std::vector<int> seeds = c["seeds"].as<std::vector<int>>();
  const auto it = std::find(seeds.begin(), seeds.end(), seed);
  if (it == seeds.end()) throw std::runtime_error(name + ": no seed " + std::to_string(seed));
  const std::size_t i = static_cast<std::size_t>(it - seeds.begin());
  OfflineFigures f;
  f.ate_m = c["upper"]["ate_m"]["per_seed"][i].as<double>();
  f.end_drift_m = c["upper"]["end_drift_m"]["per_seed"][i].as<double>();
  f.rotation_deg = c["upper"]["rotation_deg"]["per_seed"][i].as<double>();
  f.poses = c["lower"]["poses"]["per_seed"][i].as<double>();
  return f;
}

std::vector<reg::StampedPose> toPoses(const std::vector<nav_msgs::Odometry>& odometry) {
  std::vector<reg::StampedPose> poses;
  for (const nav_msgs::Odometry& msg : odometry) {
    reg::StampedPose p;
    p.t = msg.header.stamp.toSec();
    const auto& q = msg.pose.pose.orientation;
    p.p = Eigen::Vector3d(msg.pose.pose.position.x, msg.pose.pose.position.y,
                          msg.pose.pose.position.z);
    p.q = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
    poses.push_back(p);
  }
  return poses;
}

TEST(BagLive, OdometryMatchesTheOfflineRunOfTheSameBag) {
  ros::NodeHandle nh, pnh("~");
  std::string recording, baseline, ns;
  double factor = 1.25;
  pnh.param<std::string>("recording", recording, "");
  pnh.param<std::string>("baseline", baseline, "");
  pnh.param<std::string>("ns", ns, "/pointwise_lio");
  pnh.param("factor", factor, 1.25);
  std::string name, word;
  int seed = 0;
  std::ifstream(recording + "/case.txt") >> name >> word >> seed;  // "<case> seed <n>"
  ASSERT_FALSE(name.empty()) << "no case.txt in " << recording;
  const OfflineFigures offline = offlineFigures(baseline, name, seed);
  const std::vector<reg::StampedPose> truth = reg::readTumFile(recording + "/ground_truth.tum");
  ASSERT_FALSE(truth.empty());

  pointwise_lio::test::OdometryRecorder recorder;
  recorder.subscribe(nh, ns + "/odometry");
  const double t_end = truth.back().t - 0.5;
  const double duration = truth.back().t - truth.front().t;
  ASSERT_TRUE(recorder.waitUntilStamp(t_end, 60.0 + 3.0 * duration));
  ros::WallDuration(0.5).sleep();
  const std::vector<nav_msgs::Odometry> odometry = recorder.messages();
  const reg::TrajectoryFigures live = reg::scoreAgainstTruth(truth, toPoses(odometry));
  std::printf("[figures] live %s seed %d: ATE %.5f m (offline %.5f), end drift %.5f m (offline "
              "%.5f), rotation %.4f deg (offline %.4f), %zu poses (offline %.0f)\n",
              name.c_str(), seed, live.ate_m, offline.ate_m, live.end_drift_m,
              offline.end_drift_m, live.rotation_deg, offline.rotation_deg, odometry.size(),
              offline.poses);
  // The live node fuses the same data as the offline runner, in an arrival order that the
  // playback's timing decides; `factor` bounds what that may cost.
  EXPECT_LE(live.ate_m, factor * offline.ate_m) << "ATE of the live node";
  EXPECT_LE(live.rotation_deg, factor * offline.rotation_deg) << "rotation error";
  EXPECT_LE(live.end_drift_m, std::max(factor * offline.end_drift_m, 2.0 * offline.ate_m))
      << "end drift";
  EXPECT_GE(static_cast<double>(odometry.size()), 0.97 * offline.poses)
      << "the live node published fewer poses than the offline run wrote";
}

}  // namespace

int main(int argc, char** argv) {
  return pointwise_lio::test::runRosTests(argc, argv, "bag_live_test", 2);
}
