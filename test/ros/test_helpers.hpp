// Helpers of the rostest checkers: wall-clock waiting, the odometry recorder, and readers for
// the files the services write (PCD header + payload size, TUM lines).
#pragma once

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "synthetic_scene.hpp"

namespace pointwise_lio::test {

/// Waits (wall clock, spinning elsewhere) until `done` or `timeout_s`; true when done.
inline bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.05).sleep();
  }
  return done();
}

/// Keeps every nav_msgs/Odometry message of one topic; the callbacks come from the checker's
/// AsyncSpinner, the test thread reads copies.
class OdometryRecorder {
 public:
  void subscribe(ros::NodeHandle& nh, const std::string& topic) {
    topic_ = topic;
    sub_ = nh.subscribe<nav_msgs::Odometry>(topic, 5000,
                                            [this](const nav_msgs::Odometry::ConstPtr& msg) {
                                              std::lock_guard<std::mutex> lock(mutex_);
                                              messages_.push_back(*msg);
                                            });
  }

  /// Header stamp of the newest message (s), 0 before the first.
  double lastStamp() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_.empty() ? 0.0 : messages_.back().header.stamp.toSec();
  }

  std::vector<nav_msgs::Odometry> messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }

  /// Waits (wall clock) until a message stamped at or after `t_end` arrived.
  ::testing::AssertionResult waitUntilStamp(double t_end, double timeout_s) const {
    if (waitFor([&] { return lastStamp() >= t_end; }, timeout_s)) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "odometry on " << topic_ << " did not reach the end of the recording in "
           << timeout_s << " s (last stamp " << lastStamp() << ", wanted " << t_end << ")";
  }

 private:
  mutable std::mutex mutex_;
  std::vector<nav_msgs::Odometry> messages_;
  std::string topic_;
  ros::Subscriber sub_;
};

struct PositionError {
  double rms_m = 0.0;
  double max_m = 0.0;
};

/// Position error of odometry messages against the synthetic scene's analytic ground truth
/// (base_link = IMU frame in the test config).
inline PositionError positionError(const std::vector<nav_msgs::Odometry>& odometry,
                                   const SceneSettings& scene) {
  PositionError e;
  double sum_sq = 0.0;
  for (const nav_msgs::Odometry& msg : odometry) {
    const Pose truth = groundTruth(scene, msg.header.stamp.toSec());
    const Eigen::Vector3d p(msg.pose.pose.position.x, msg.pose.pose.position.y,
                            msg.pose.pose.position.z);
    const double error = (p - truth.p_world_imu).norm();
    e.max_m = std::max(e.max_m, error);
    sum_sq += error * error;
  }
  if (!odometry.empty()) e.rms_m = std::sqrt(sum_sq / odometry.size());
  return e;
}

struct PcdInfo {
  bool ok = false;
  std::string error;
  long points = -1;
  std::vector<std::string> fields;
  std::size_t payload_bytes = 0;
};

/// Reads a binary PCD header and checks that the payload holds exactly POINTS x 12 bytes.
inline PcdInfo readPcd(const std::string& path) {
  PcdInfo info;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    info.error = "cannot open " + path;
    return info;
  }
  std::string line, data_kind;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "FIELDS") {
      for (std::string f; words >> f;) info.fields.push_back(f);
    } else if (key == "POINTS") {
      words >> info.points;
    } else if (key == "DATA") {
      words >> data_kind;
      break;
    }
  }
  const std::streampos header_end = in.tellg();
  in.seekg(0, std::ios::end);
  info.payload_bytes = static_cast<std::size_t>(in.tellg() - header_end);
  if (data_kind != "binary") {
    info.error = "DATA is '" + data_kind + "', expected binary";
  } else if (info.points < 0 || info.payload_bytes != static_cast<std::size_t>(info.points) * 12) {
    info.error = "payload of " + std::to_string(info.payload_bytes) + " bytes for " +
                 std::to_string(info.points) + " x y z float32 points";
  } else {
    info.ok = true;
  }
  return info;
}

struct TumPose {
  double t, x, y, z, qx, qy, qz, qw;
};

/// Parses "t x y z qx qy qz qw" lines; `error` names the first bad line.
inline std::vector<TumPose> readTum(const std::string& path, std::string& error) {
  std::vector<TumPose> poses;
  std::ifstream in(path);
  if (!in) error = "cannot open " + path;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    TumPose p{};
    std::string extra;
    if (!(words >> p.t >> p.x >> p.y >> p.z >> p.qx >> p.qy >> p.qz >> p.qw) || (words >> extra)) {
      error = path + ":" + std::to_string(number) + ": not 8 numbers: " + line;
      break;
    }
    poses.push_back(p);
  }
  return poses;
}

/// A fresh directory under /tmp.
inline std::string makeTempDir(const std::string& stem) {
  std::string pattern = "/tmp/" + stem + "_XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const char* dir = mkdtemp(buffer.data());
  return dir ? std::string(dir) : std::string("/tmp");
}

/// The main() of every rostest checker: gtest and ROS initialised, callbacks served by an
/// AsyncSpinner of `threads` while the tests run, ROS shut down after them.
inline int runRosTests(int argc, char** argv, const char* node_name, int threads) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::AsyncSpinner spinner(threads);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}

}  // namespace pointwise_lio::test
