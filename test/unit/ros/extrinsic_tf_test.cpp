// lidar/extrinsic_from_tf: T_imu_lidar from a TF tree (direct, through a chain, missing), and
// the offline runner reading the bag's /tf_static gives the run of the configured extrinsic,
// not the run of its inverse (the direction check).
#include "pointwise_lio/ros/extrinsic_tf.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "pointwise_lio/ros/livox_custom_msg.hpp"
#include "pointwise_lio/ros/offline_runner.hpp"

namespace pointwise_lio::ros1 {
namespace {

// A LiDAR 0.3 m ahead of and 0.1 m above the IMU, yawed 25 deg and rolled 10 deg.
Eigen::Isometry3d testExtrinsic() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.436, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.175, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() << 0.3, -0.05, 0.1;
  return T;
}

geometry_msgs::TransformStamped transform(const Eigen::Isometry3d& T_parent_child,
                                          const std::string& parent, const std::string& child) {
  geometry_msgs::TransformStamped msg = tf2::eigenToTransform(T_parent_child);
  msg.header.frame_id = parent;
  msg.child_frame_id = child;
  msg.header.stamp.fromSec(1700000000.0);
  return msg;
}

TEST(ExtrinsicTf, ParentImuChildLidarIsTImuLidar) {
  tf2::BufferCore buffer;
  const Eigen::Isometry3d T = testExtrinsic();
  buffer.setTransform(transform(T, "imu_link", "velodyne"), "test", true);
  const ExtrinsicLookup lookup = lookupExtrinsic(buffer, "imu_link", "velodyne");
  ASSERT_TRUE(lookup.ok) << lookup.error;
  // It maps LiDAR points into the IMU frame: the LiDAR origin lands on the translation.
  const Eigen::Vector3d p_lidar(1.0, 2.0, 3.0);
  EXPECT_LT((lookup.T_imu_lidar * p_lidar - (T.linear() * p_lidar + T.translation())).norm(),
            1e-12);
  EXPECT_LT((lookup.T_imu_lidar * Eigen::Vector3d::Zero() - T.translation()).norm(), 1e-12);

  core::LidarConfig lidar;
  setExtrinsic(lidar, lookup.T_imu_lidar);
  EXPECT_LT((lidar.p_imu_lidar() - T.translation()).norm(), 1e-12);
  EXPECT_LT((lidar.R_imu_lidar() - T.linear()).norm(), 1e-12);
}

TEST(ExtrinsicTf, ChainThroughTheBaseFrame) {
  tf2::BufferCore buffer;
  Eigen::Isometry3d T_base_imu = Eigen::Isometry3d::Identity();
  T_base_imu.translation() << 0.1, 0.0, 0.2;
  T_base_imu.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Isometry3d T_base_lidar = T_base_imu * testExtrinsic();
  buffer.setTransform(transform(T_base_imu, "base_link", "imu_link"), "test", true);
  buffer.setTransform(transform(T_base_lidar, "base_link", "velodyne"), "test", true);
  const ExtrinsicLookup lookup = lookupExtrinsic(buffer, "imu_link", "velodyne");
  ASSERT_TRUE(lookup.ok) << lookup.error;
  EXPECT_LT((lookup.T_imu_lidar.matrix() - testExtrinsic().matrix()).norm(), 1e-9);
}

TEST(ExtrinsicTf, MissingTransformNamesTheFramesAndTheFix) {
  tf2::BufferCore buffer;
  buffer.setTransform(transform(testExtrinsic(), "base_link", "os_sensor"), "test", true);
  const ExtrinsicLookup lookup = lookupExtrinsic(buffer, "imu_link", "velodyne");
  EXPECT_FALSE(lookup.ok);
  EXPECT_NE(lookup.error.find("frames in TF: "), std::string::npos) << lookup.error;
  EXPECT_NE(lookup.error.find("os_sensor"), std::string::npos) << lookup.error;
  const std::string message = waitingForExtrinsicMessage("imu_link", "velodyne", lookup.error);
  EXPECT_EQ(message.rfind("waiting for static TF imu_link <- velodyne", 0), 0u) << message;
  EXPECT_NE(message.find("lidar/extrinsic_from_tf: false"), std::string::npos) << message;
}

// --- The offline runner with the extrinsic in the bag's /tf_static -------------------------

constexpr double kT0 = 1700000000.0;

// 1 s of static IMU at 200 Hz and 10 Livox scans of a box room (walls at x = +-8, y = +-6,
// z = -1.5 / +3 in the LiDAR frame); /tf_static holds `tf` when given.
std::string writeBag(const std::string& path, const geometry_msgs::TransformStamped* tf) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  if (tf) {
    tf2_msgs::TFMessage msg;
    msg.transforms.push_back(*tf);
    bag.write("/tf_static", ros::Time(kT0), msg);
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 200; ++i) {
    sensor_msgs::Imu imu;
    imu.header.stamp.fromSec(kT0 + i * 0.005);
    imu.linear_acceleration.z = 9.81 + noise(rng);
    imu.angular_velocity.x = 0.001 * noise(rng);
    bag.write("/imu", imu.header.stamp, imu);
  }
  for (int s = 0; s < 10; ++s) {
    livox2::CustomMsg msg;
    msg.header.stamp.fromSec(kT0 + 0.02 + 0.1 * s);
    msg.timebase = static_cast<std::uint64_t>(std::llround(msg.header.stamp.toSec() * 1e9));
    for (int k = 0; k < 3000; ++k) {
      const Eigen::Vector3d d(std::cos(0.61 * k) * std::cos(std::sin(1.3 * k) * 0.7),
                              std::sin(0.61 * k) * std::cos(std::sin(1.3 * k) * 0.7),
                              std::sin(std::sin(1.3 * k) * 0.7));
      const double range =
          std::min({8.0 / std::max(std::abs(d.x()), 1e-3), 6.0 / std::max(std::abs(d.y()), 1e-3),
                    (d.z() < 0 ? 1.5 : 3.0) / std::max(std::abs(d.z()), 1e-3)});
      livox2::CustomPoint p;
      p.offset_time = static_cast<std::uint32_t>(k * 33000);
      p.x = static_cast<float>(range * d.x());
      p.y = static_cast<float>(range * d.y());
      p.z = static_cast<float>(range * d.z());
      msg.points.push_back(p);
    }
    msg.point_num = static_cast<std::uint32_t>(msg.points.size());
    bag.write("/livox/lidar", msg.header.stamp, msg);
  }
  bag.close();
  return path;
}

std::vector<Eigen::Vector3f> readPcdPoints(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  long count = 0;
  while (std::getline(in, line) && line.rfind("DATA", 0) != 0) {
    if (line.rfind("POINTS ", 0) == 0) count = std::stol(line.substr(7));
  }
  std::vector<Eigen::Vector3f> points(static_cast<std::size_t>(count));
  in.read(reinterpret_cast<char*>(points.data()), count * 12);
  return points;
}

// Mean distance from each point of `a` to its nearest point of `b` (brute force, small maps).
double meanNearest(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  double sum = 0.0;
  for (const auto& p : a) {
    float best = std::numeric_limits<float>::max();
    for (const auto& q : b) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return a.empty() ? 1e9 : sum / a.size();
}

std::vector<Eigen::Vector3f> runMap(const std::string& bag, const std::string& name,
                                    std::vector<std::string> overrides) {
  RunnerOptions options;
  options.bag_path = bag;
  options.output_dir = ::testing::TempDir() + "/pwlio_extrinsic_tf_" + name;
  options.quiet = true;
  overrides.insert(overrides.end(), {"lidar_topic=/livox/lidar", "lidar/max_range=100",
                                     "node/imu_frame=imu_link", "node/lidar_frame=livox_frame"});
  options.overrides = overrides;
  const RunnerStats stats = OfflineRunner(options).run();
  EXPECT_EQ(stats.scans, 10u) << name;
  EXPECT_GT(stats.odometry, 50u) << name << ": " << stats.init_status;
  return readPcdPoints(options.output_dir + "/map.pcd");
}

std::string vectorText(const Eigen::Vector3d& v) {
  std::ostringstream text;
  text.precision(17);
  text << "[" << v.x() << "," << v.y() << "," << v.z() << "]";
  return text.str();
}

TEST(ExtrinsicTf, RunnerReadsTfStaticLikeTheConfiguredExtrinsic) {
  const Eigen::Isometry3d T = testExtrinsic();
  const std::string tmp = ::testing::TempDir();
  const auto tf = transform(T, "imu_link", "livox_frame");
  const std::string tf_bag = writeBag(tmp + "/pwlio_extrinsic_tf.bag", &tf);
  const std::string plain_bag = writeBag(tmp + "/pwlio_extrinsic_plain.bag", nullptr);

  auto configured = [&](const Eigen::Isometry3d& E) -> std::vector<std::string> {
    const Eigen::Quaterniond r(E.linear());
    return {"lidar/extrinsic_translation=" + vectorText(E.translation()),
            "lidar/extrinsic_quaternion_xyzw=[" + std::to_string(r.x()) + "," +
                std::to_string(r.y()) + "," + std::to_string(r.z()) + "," + std::to_string(r.w()) +
                "]"};
  };
  const auto from_tf = runMap(tf_bag, "from_tf", {"lidar/extrinsic_from_tf=true"});
  const auto given = runMap(plain_bag, "given", configured(T));
  const auto inverse = runMap(plain_bag, "inverse", configured(T.inverse()));
  const auto identity = runMap(plain_bag, "identity", {});
  ASSERT_GT(from_tf.size(), 500u);
  const double same = meanNearest(from_tf, given);
  const double vs_inverse = meanNearest(from_tf, inverse);
  const double vs_identity = meanNearest(from_tf, identity);
  std::printf(
      "map from /tf_static vs configured: %.5f m, vs inverse: %.3f m, vs identity: %.3f m "
      "(mean nearest-point distance, %zu points)\n",
      same, vs_inverse, vs_identity, from_tf.size());
  EXPECT_LT(same, 1e-3);
  EXPECT_GT(vs_inverse, 0.1) << "the inverse extrinsic must give another map";
  EXPECT_GT(vs_identity, 0.1);

  // Missing: the error names the frames and what /tf_static holds.
  RunnerOptions options;
  options.bag_path = plain_bag;
  options.output_dir = tmp + "/pwlio_extrinsic_tf_missing";
  options.quiet = true;
  options.overrides = {"lidar_topic=/livox/lidar", "lidar/extrinsic_from_tf=true"};
  try {
    OfflineRunner(options).run();
    ADD_FAILURE() << "a bag without /tf_static must be refused";
  } catch (const std::runtime_error& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("0 transforms on /tf_static) has no imu_link <- lidar_link"),
              std::string::npos)
        << text;
  }
}

}  // namespace
}  // namespace pointwise_lio::ros1
