// rostest checker (bad_input.test): feeds the running node a live static IMU stream and, on the
// LiDAR topic, empty, missing-field, NaN, random, truncated and wrongly typed clouds, a message of
// the wrong type, then valid PointCloud2 and Livox CustomMsg sweeps. The node must stay alive,
// count the refused clouds in its diagnostics, keep publishing odometry and accept the valid data.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "pointwise_lio/ros/livox_custom_msg.hpp"
#include "synthetic_scene.hpp"
#include "test_helpers.hpp"

namespace {

using pointwise_lio::test::waitFor;
using sensor_msgs::PointField;

sensor_msgs::PointCloud2 cloud(const std::vector<std::pair<std::string, std::uint8_t>>& fields,
                               std::size_t points) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = "lidar_link";
  std::uint32_t offset = 0;
  for (const auto& [name, type] : fields) {
    PointField field;
    field.name = name;
    field.offset = offset;
    field.datatype = type;
    field.count = 1;
    msg.fields.push_back(field);
    offset += type == PointField::FLOAT64 ? 8 : type == PointField::UINT8 ? 1 : 4;
  }
  msg.point_step = offset;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(points);
  msg.row_step = msg.point_step * msg.width;
  msg.data.assign(msg.row_step, 0);
  return msg;
}

const std::vector<std::pair<std::string, std::uint8_t>> kXyzT = {
    {"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"z", PointField::FLOAT32},
    {"t", PointField::UINT32}};

/// A valid sweep of the synthetic room seen from rest, stamped now.
std::vector<pointwise_lio::test::LidarPoint> staticSweep(double t_start) {
  pointwise_lio::test::SceneSettings scene;
  scene.t0 = 1e9;  // far future: the trajectory is still at rest
  return pointwise_lio::test::sweep(scene, t_start);
}

sensor_msgs::PointCloud2 validCloud() {
  const double t_start = ros::Time::now().toSec() - 0.1;
  const auto points = staticSweep(t_start);
  sensor_msgs::PointCloud2 msg = cloud(kXyzT, points.size());
  msg.header.stamp = ros::Time(t_start);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto t_ns = static_cast<std::uint32_t>((points[i].t - t_start) * 1e9);
    std::memcpy(&msg.data[i * 16], points[i].p_lidar.data(), 12);
    std::memcpy(&msg.data[i * 16 + 12], &t_ns, 4);
  }
  return msg;
}

pointwise_lio::ros1::livox2::CustomMsg validLivox() {
  const double t_start = ros::Time::now().toSec() - 0.1;
  pointwise_lio::ros1::livox2::CustomMsg msg;
  msg.header.stamp = ros::Time(t_start);
  msg.header.frame_id = "lidar_link";
  msg.timebase = static_cast<std::uint64_t>(t_start * 1e9);
  for (const auto& p : staticSweep(t_start)) {
    pointwise_lio::ros1::livox2::CustomPoint out;
    out.offset_time = static_cast<std::uint32_t>((p.t - t_start) * 1e9);
    out.x = p.p_lidar.x();
    out.y = p.p_lidar.y();
    out.z = p.p_lidar.z();
    out.line = static_cast<std::uint8_t>(p.ring);
    msg.points.push_back(out);
  }
  msg.point_num = static_cast<std::uint32_t>(msg.points.size());
  return msg;
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    pnh_.param<std::string>("ns", ns_, "/pointwise_lio");
    diag_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 10, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& status : msg->status) {
            // Status names are "<node name>: inputs" / "<node name>: estimator".
            const std::string node = status.name.substr(0, status.name.find(':'));
            for (const auto& kv : status.values) values_[node + "/" + kv.key] = kv.value;
          }
        });
    odom_sub_ = nh_.subscribe<nav_msgs::Odometry>(
        ns_ + "/odometry", 100, [this](const nav_msgs::Odometry::ConstPtr&) { ++odometry_; });
    imu_pub_ = nh_.advertise<sensor_msgs::Imu>("/imu", 100);
    imu_thread_ = std::thread([this] { publishImu(); });
  }
  void TearDown() override {
    stop_ = true;
    imu_thread_.join();
  }

  void publishImu() {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.005);
    ros::WallRate rate(200.0);
    while (!stop_ && ros::ok()) {
      sensor_msgs::Imu msg;
      msg.header.stamp = ros::Time::now();
      msg.header.frame_id = "imu_link";
      msg.angular_velocity.x = noise(rng);
      msg.angular_velocity.y = noise(rng);
      msg.angular_velocity.z = noise(rng);
      msg.linear_acceleration.x = noise(rng);
      msg.linear_acceleration.y = noise(rng);
      msg.linear_acceleration.z = 9.81 + noise(rng);
      imu_pub_.publish(msg);
      rate.sleep();
    }
  }

  std::string text(const std::string& key, const std::string& node = "pointwise_lio") {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = values_.find(node + "/" + key);
    return it == values_.end() ? "" : it->second;
  }
  long value(const std::string& key, const std::string& node = "pointwise_lio") {
    const std::string v = text(key, node);
    return v.empty() ? -1 : std::atol(v.c_str());
  }

  template <class Msg>
  ros::Publisher connectedPublisher(const std::string& topic) {
    ros::Publisher pub = nh_.advertise<Msg>(topic, 10);
    EXPECT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }, 10.0))
        << "the node does not subscribe to " << topic << " ("
        << ros::message_traits::datatype<Msg>() << ")";
    return pub;
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  std::string ns_;
  std::mutex mutex_;
  std::map<std::string, std::string> values_;  ///< "<node>/<key>" -> value
  std::atomic<std::size_t> odometry_{0};
  std::atomic<bool> stop_{false};
  ros::Subscriber diag_sub_, odom_sub_;
  ros::Publisher imu_pub_;
  std::thread imu_thread_;
};

TEST_F(BadInput, NodeSurvivesAndReports) {
  ASSERT_TRUE(waitFor([&] { return imu_pub_.getNumSubscribers() > 0; }, 20.0)) << "node not up";
  ASSERT_TRUE(waitFor([&] { return value("clouds refused") == 0; }, 10.0)) << "no diagnostics";

  // 1. A message of the wrong type on the LiDAR topic: refused, and the node subscribes again
  //    so that the real LiDAR publisher can still connect.
  {
    ros::Publisher pub = connectedPublisher<sensor_msgs::Imu>("/points");
    for (int i = 0; i < 3; ++i) {
      pub.publish(sensor_msgs::Imu());
      ros::WallDuration(0.1).sleep();
    }
    ASSERT_TRUE(waitFor([&] { return value("clouds refused") >= 1; }, 5.0));
    EXPECT_NE(text("last cloud error").find("sensor_msgs/Imu"), std::string::npos)
        << text("last cloud error");
  }
  ros::WallDuration(1.0).sleep();

  // 2. Bad PointCloud2 messages, one at a time: each of them must be refused with its reason,
  //    except the random bytes, which may be read (a few random points are valid; #14).
  struct Bad {
    sensor_msgs::PointCloud2 msg;
    const char* what;
    const char* reason;  ///< text the refusal must contain; nullptr: refused or read
  };
  std::vector<Bad> bad;
  bad.push_back({cloud(kXyzT, 0), "empty", "empty cloud"});
  bad.push_back({cloud({{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}}, 100), "no z",
                 "cloud has no x, y, z fields (fields: x"});
  sensor_msgs::PointCloud2 nan_cloud = cloud(kXyzT, 500);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < 500; ++i) std::memcpy(&nan_cloud.data[i * 16], &nan, 4);
  bad.push_back({nan_cloud, "NaN x", "all 500 points are NaN, Inf or zero"});
  sensor_msgs::PointCloud2 random_cloud = cloud(kXyzT, 2000);
  std::mt19937 rng(11);
  for (auto& byte : random_cloud.data) byte = static_cast<std::uint8_t>(rng());
  bad.push_back({random_cloud, "random bytes", nullptr});
  sensor_msgs::PointCloud2 truncated = cloud(kXyzT, 1000);
  truncated.data.resize(truncated.data.size() / 2);
  bad.push_back({truncated, "truncated data", "data size"});
  bad.push_back({cloud({{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32},
                        {"z", PointField::INT8}}, 100),
                 "int8 z, all zero", "all 100 points are NaN, Inf or zero"});
  const long scans_before = value("scans processed");
  std::size_t must_refuse = 0, refused_of_those = 0;
  {
    ros::Publisher pub = connectedPublisher<sensor_msgs::PointCloud2>("/points");
    for (Bad& b : bad) {
      const long received = value("clouds received"), refused = value("clouds refused");
      b.msg.header.stamp = ros::Time::now();
      pub.publish(b.msg);
      ASSERT_TRUE(waitFor([&] { return value("clouds received") > received; }, 10.0))
          << "the " << b.what << " cloud did not arrive";
      const bool was_refused = value("clouds refused") > refused;
      const std::string error = text("last cloud error");
      std::printf("bad cloud (%s): %s%s\n", b.what, was_refused ? "refused: " : "read",
                  was_refused ? error.c_str() : "");
      if (b.reason == nullptr) continue;
      ++must_refuse;
      refused_of_those += was_refused;
      EXPECT_TRUE(was_refused) << "the " << b.what << " cloud was not refused";
      if (was_refused) {
        EXPECT_NE(error.find(b.reason), std::string::npos)
            << "the " << b.what << " cloud: '" << error << "' does not say '" << b.reason << "'";
      }
    }
    for (int i = 0; i < 5; ++i) {
      pub.publish(validCloud());
      ros::WallDuration(0.1).sleep();
    }
  }
  std::printf("refused %zu of the %zu clouds that must be refused; scans processed %ld -> %ld\n",
              refused_of_those, must_refuse, scans_before, value("scans processed"));
  EXPECT_EQ(refused_of_those, must_refuse);
  ASSERT_TRUE(waitFor([&] { return value("scans processed") >= scans_before + 3; }, 10.0))
      << "valid sweeps were not processed";

  // Alive: odometry keeps coming and the services answer.
  const std::size_t odometry_before = odometry_;
  EXPECT_TRUE(waitFor([&] { return odometry_ > odometry_before + 50; }, 5.0))
      << "odometry stopped (" << odometry_ << " messages)";
  std_srvs::Trigger reset;
  EXPECT_TRUE(ros::service::call(ns_ + "/reset", reset));
  EXPECT_TRUE(reset.response.success);
}

TEST_F(BadInput, LivoxCustomMsgIsRead) {
  const std::string node = "pointwise_lio_livox";
  ros::Publisher pub = connectedPublisher<pointwise_lio::ros1::livox2::CustomMsg>("/livox/lidar");
  for (int i = 0; i < 8; ++i) {
    pub.publish(validLivox());
    ros::WallDuration(0.1).sleep();
  }
  ASSERT_TRUE(waitFor([&] { return value("clouds received", node) >= 8; }, 10.0))
      << value("clouds received", node);
  ros::WallDuration(1.5).sleep();
  EXPECT_EQ(value("clouds refused", node), 0) << text("last cloud error", node);
  std::printf("Livox point times: %s\n", text("point times", node).c_str());
  EXPECT_NE(text("point times", node).find("livox_ros_driver2/CustomMsg"), std::string::npos)
      << text("point times", node);
  EXPECT_GE(value("scans processed", node), 4);
}

// IMU faults through the node: NaN and all-zero samples are refused, the stamps jump back by
// 10 s (a looped bag): the node resets with the reason, re-initialises and publishes odometry
// again, never a NaN.
TEST_F(BadInput, ClockJumpBackResetsAndCarriesOn) {
  const std::string node = "pointwise_lio_faults";
  std::atomic<std::size_t> odometry{0}, non_finite{0};
  ros::Subscriber sub = nh_.subscribe<nav_msgs::Odometry>(
      "/" + node + "/odometry", 100, [&](const nav_msgs::Odometry::ConstPtr& msg) {
        ++odometry;
        const auto& p = msg->pose.pose.position;
        if (!std::isfinite(p.x + p.y + p.z + msg->pose.pose.orientation.w)) ++non_finite;
      });
  ros::Publisher pub = connectedPublisher<sensor_msgs::Imu>("/imu_faults");
  auto publishFor = [&](double seconds, double stamp_offset_s) {
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.005);
    ros::WallRate rate(200.0);
    for (int i = 0; i < static_cast<int>(seconds * 200); ++i) {
      sensor_msgs::Imu msg;
      msg.header.stamp = ros::Time::now() - ros::Duration(stamp_offset_s);
      msg.header.frame_id = "imu_link";
      msg.angular_velocity.x = noise(rng);
      msg.linear_acceleration.z = 9.81 + noise(rng);
      if (i == 50) msg.angular_velocity.y = std::numeric_limits<double>::quiet_NaN();
      if (i == 60) msg.linear_acceleration.z = 0.0, msg.angular_velocity.x = 0.0;
      pub.publish(msg);
      rate.sleep();
    }
  };
  publishFor(4.0, 0.0);
  ASSERT_TRUE(waitFor([&] { return odometry > 100; }, 5.0)) << "no odometry before the jump";
  EXPECT_GE(value("IMU refused", node), 2) << "NaN and all-zero samples must be refused";
  publishFor(5.0, 10.0);  // the bag loops: stamps 10 s back
  ros::WallDuration(1.5).sleep();
  EXPECT_GE(value("clock jumps back (reset)", node), 1);
  EXPECT_GE(value("resets", node), 1);
  EXPECT_NE(text("last reset reason", node).find("clock jumped back by"), std::string::npos)
      << text("last reset reason", node);
  // The 1.5 s pause above is an IMU gap beyond health/max_imu_gap: one more reset, a static start
  // 0.5 s into this stream, its odometry withheld until the start stands (init/static_check_span,
  // 1 s without a LiDAR), then released at once; wait for it to arrive.
  const std::size_t before = odometry;
  publishFor(3.0, 10.0);
  EXPECT_TRUE(waitFor([&] { return odometry > before + 100; }, 3.0))
      << "no odometry after the reset: " << odometry - before << " poses";
  EXPECT_EQ(non_finite, 0u);
}


// An input silent for node/input_timeout (2 s): the node warns on /rosout every 5 s, naming the
// silent topic and the topics that carry its type (docs/ROBUSTNESS.md #44). The fourth node
// subscribes to /imu_silent and /points_silent, where nothing is published; an Imu and a
// PointCloud2 publisher on other topics must be named as the candidates.
TEST_F(BadInput, SilentInputsAreWarnedWithTheTopicsOfTheirType) {
  const std::string node = "/pointwise_lio_silent";
  struct Warning {
    double wall_s;
    std::string text;
  };
  std::mutex mutex;
  std::vector<Warning> warnings;
  ros::Subscriber sub = nh_.subscribe<rosgraph_msgs::Log>(
      "/rosout", 100, [&](const rosgraph_msgs::Log::ConstPtr& log) {
        if (log->name != node || log->level != rosgraph_msgs::Log::WARN) return;
        std::lock_guard<std::mutex> lock(mutex);
        warnings.push_back({ros::WallTime::now().toSec(), log->msg});
      });
  ros::Publisher other_imu = nh_.advertise<sensor_msgs::Imu>("/imu_elsewhere", 1);
  ros::Publisher other_cloud = nh_.advertise<sensor_msgs::PointCloud2>("/points_elsewhere", 1);
  // Only warnings made once the master knows both publishers.
  const double t_known = ros::WallTime::now().toSec() + 0.5;
  auto count = [&](const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex);
    std::size_t n = 0;
    for (const Warning& w : warnings) {
      n += w.wall_s > t_known && w.text.find(text) != std::string::npos;
    }
    return n;
  };
  const std::string cloud = "no point cloud on /points_silent for";
  const std::string imu = "no sensor_msgs/Imu on /imu_silent for";
  ASSERT_TRUE(waitFor([&] { return count(cloud) >= 2 && count(imu) >= 2; }, 20.0))
      << count(cloud) << " cloud and " << count(imu) << " IMU silence warnings";
  std::lock_guard<std::mutex> lock(mutex);
  std::vector<double> cloud_times;
  for (const Warning& w : warnings) {
    std::printf("silence warning: %s\n", w.text.c_str());
    if (w.wall_s <= t_known || w.text.find(cloud) == std::string::npos) continue;
    cloud_times.push_back(w.wall_s);
    EXPECT_NE(w.text.find("/points_elsewhere"), std::string::npos) << w.text;
  }
  for (const Warning& w : warnings) {
    if (w.wall_s > t_known && w.text.find(imu) != std::string::npos) {
      EXPECT_NE(w.text.find("/imu_elsewhere"), std::string::npos) << w.text;
    }
  }
  EXPECT_GT(cloud_times[1] - cloud_times[0], 4.5) << "warned more often than every 5 s";
  EXPECT_LT(cloud_times[1] - cloud_times[0], 6.5) << "not repeated every 5 s";
}

}  // namespace

int main(int argc, char** argv) {
  return pointwise_lio::test::runRosTests(argc, argv, "bad_input_test", 2);
}
