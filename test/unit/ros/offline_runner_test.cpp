// Offline runner: command line, configuration errors, a missing topic named with the bag's
// topics, and whole runs (a synthetic Livox bag written here, and real Ouster bags) checked
// through the files it writes.
#include "pointwise_lio/ros/offline_runner.hpp"

#include <dirent.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "pointwise_lio/ros/livox_custom_msg.hpp"
#include "pointwise_lio/ros/params.hpp"
#include "real_data.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t countLines(const std::string& path) {
  const std::string text = readFile(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// The numbers of the JSON array "name": [a, b, ...] in `json` (empty when absent).
std::vector<double> jsonArray(const std::string& json, const std::string& name) {
  std::vector<double> values;
  const std::size_t key = json.find("\"" + name + "\": [");
  if (key == std::string::npos) return values;
  const std::size_t begin = json.find('[', key) + 1;
  std::istringstream items(json.substr(begin, json.find(']', begin) - begin));
  std::string item;
  while (std::getline(items, item, ',')) values.push_back(std::stod(item));
  return values;
}

std::string runError(const RunnerOptions& options) {
  try {
    OfflineRunner runner(options);
    runner.run();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(OfflineRunner, ParsesTheCommandLine) {
  const char* argv[] = {"run_bag", "--bag", "a.bag", "--config", "x.yaml", "--config",
                        "y.yaml",  "--output", "out", "--set", "imu/gyro_range=20", "--quiet"};
  const RunnerOptions o = parseRunnerArgs(12, argv);
  EXPECT_EQ(o.bag_path, "a.bag");
  EXPECT_EQ(o.config_files, (std::vector<std::string>{"x.yaml", "y.yaml"}));
  EXPECT_EQ(o.output_dir, "out");
  EXPECT_EQ(o.overrides, std::vector<std::string>{"imu/gyro_range=20"});
  EXPECT_TRUE(o.quiet);
  const char* missing[] = {"run_bag", "--bag", "a.bag"};
  EXPECT_THROW(parseRunnerArgs(3, missing), std::invalid_argument);
  const char* unknown[] = {"run_bag", "--bag", "a.bag", "--output", "o", "--fast"};
  EXPECT_THROW(parseRunnerArgs(6, unknown), std::invalid_argument);
  const char* dangling[] = {"run_bag", "--bag"};
  EXPECT_THROW(parseRunnerArgs(2, dangling), std::invalid_argument);
}

TEST(OfflineRunner, ConfigurationErrorsAreNamed) {
  RunnerOptions options;
  options.bag_path = "unused.bag";
  options.output_dir = ::testing::TempDir();
  options.overrides = {"imu/gyro_rnge=3"};
  EXPECT_NE(runError(options).find("did you mean 'imu/gyro_range'"), std::string::npos);
  options.overrides = {"node/publish_tf=false", "cloud/time_unit=ns"};  // node keys are known
  EXPECT_NE(runError(options).find("cannot open bag 'unused.bag'"), std::string::npos);
  options.overrides = {"cloud/time_unit=hours"};
  EXPECT_NE(runError(options).find("cloud/time_unit"), std::string::npos);
}

// A synthetic Livox recording: 1 s of static IMU at 200 Hz and 10 CustomMsg scans of a room.
std::string writeLivoxBag(const std::string& path, std::size_t& points_written) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const double t0 = 1700000000.0;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 200; ++i) {
    sensor_msgs::Imu imu;
    imu.header.stamp.fromSec(t0 + i * 0.005);
    imu.angular_velocity.x = noise(rng) * 0.1;
    imu.linear_acceleration.z = 9.81 + noise(rng);
    bag.write("/livox/imu", imu.header.stamp, imu);
  }
  points_written = 0;
  for (int s = 0; s < 10; ++s) {
    livox2::CustomMsg msg;
    msg.header.stamp.fromSec(t0 + 0.02 + s * 0.1);
    msg.timebase = static_cast<std::uint64_t>(std::llround(msg.header.stamp.toSec() * 1e9));
    for (int k = 0; k < 2000; ++k) {
      const double a = 0.61 * k, b = std::sin(1.3 * k) * 0.6;
      livox2::CustomPoint p;
      p.offset_time = static_cast<std::uint32_t>(k * 50000);  // 0.1 s per scan
      const double range = 8.0 / std::max(std::abs(std::cos(b) * std::cos(a)), 0.2);
      p.x = static_cast<float>(range * std::cos(b) * std::cos(a));
      p.y = static_cast<float>(range * std::cos(b) * std::sin(a));
      p.z = static_cast<float>(range * std::sin(b));
      msg.points.push_back(p);
    }
    msg.point_num = static_cast<std::uint32_t>(msg.points.size());
    points_written += msg.points.size();
    bag.write("/livox/lidar", msg.header.stamp, msg);
  }
  bag.close();
  return path;
}

TEST(OfflineRunner, RunsASyntheticLivoxBagAndWritesItsOutputs) {
  const std::string dir = ::testing::TempDir() + "/pwlio_runner_livox";
  std::size_t points_written = 0;
  RunnerOptions options;
  options.bag_path = writeLivoxBag(::testing::TempDir() + "/pwlio_livox.bag", points_written);
  options.output_dir = dir;
  options.quiet = true;
  options.overrides = {"imu_topic=/livox/imu", "lidar_topic=livox/lidar",
                       "imu_input/preset=bmi088", "lidar/max_range=200"};
  OfflineRunner runner(options);
  EXPECT_NE(runner.parameterListing().find("imu_input/preset"), std::string::npos);
  const RunnerStats stats = runner.run();
  EXPECT_EQ(stats.scans, 10u);
  EXPECT_EQ(stats.scans_refused, 0u);
  EXPECT_EQ(stats.imu_samples, 200u);
  EXPECT_EQ(stats.points, points_written);  // nothing dropped by the adapter
  EXPECT_EQ(stats.cloud_decision.rfind("livox_ros_driver2/CustomMsg", 0), 0u);
  EXPECT_TRUE(stats.clock_message.empty());
  EXPECT_NEAR(stats.duration_s, 0.995, 1e-6);
  EXPECT_GT(stats.odometry, 0u);
  EXPECT_EQ(countLines(dir + "/trajectory.tum"), stats.odometry);
  const std::string json = readFile(dir + "/stats.json");
  EXPECT_NE(json.find("\"scans\": 10,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"imu_samples\": 200,"), std::string::npos);
  EXPECT_NE(json.find("\"real_time_factor\": "), std::string::npos);
  EXPECT_NE(json.find("\"scan_cpu_ms_p95\": "), std::string::npos);
  EXPECT_EQ(readFile(dir + "/map.pcd").rfind("# .PCD v0.7", 0), 0u);
  EXPECT_GT(stats.cpu_seconds, 0.0);
  EXPECT_GT(stats.peak_rss_mb, 1.0);
  // Per-scan series: one entry per scan, stamps those of the bag, CPU times their percentiles'.
  ASSERT_EQ(stats.scan_cpu_ms.size(), 10u);
  ASSERT_EQ(stats.scan_stamps.size(), 10u);
  for (std::size_t s = 0; s < 10; ++s) {
    EXPECT_NEAR(stats.scan_stamps[s], 1700000000.0 + 0.02 + 0.1 * s, 1e-6) << s;
    EXPECT_GT(stats.scan_cpu_ms[s], 0.0);
    EXPECT_LE(stats.scan_cpu_ms[s], stats.scan_cpu_ms_max);
  }
  const std::vector<double> cpu = jsonArray(json, "scan_cpu_ms");
  const std::vector<double> stamps = jsonArray(json, "scan_stamps");
  ASSERT_EQ(cpu.size(), 10u) << json;
  ASSERT_EQ(stamps.size(), 10u) << json;
  EXPECT_NEAR(stamps[9], 1700000000.92, 1e-6);
  EXPECT_NEAR(*std::max_element(cpu.begin(), cpu.end()), stats.scan_cpu_ms_max, 1e-3);
}

// trajectory.tum is streamed while running: its lines are the TUM lines of the run (time
// increasing, 8 fields), a second run over the same bag writes the same bytes (atomically, no
// temporary file left), and the series grow by scan, not by pose.
TEST(OfflineRunner, StreamedTrajectoryIsCompleteAndRepeatable) {
  const std::string dir = ::testing::TempDir() + "/pwlio_runner_stream";
  std::size_t points_written = 0;
  RunnerOptions options;
  options.bag_path = writeLivoxBag(::testing::TempDir() + "/pwlio_livox2.bag", points_written);
  options.output_dir = dir;
  options.quiet = true;
  options.overrides = {"imu_topic=/livox/imu", "lidar_topic=livox/lidar",
                       "imu_input/preset=bmi088", "lidar/max_range=200"};
  const RunnerStats first = OfflineRunner(options).run();
  const std::string text = readFile(dir + "/trajectory.tum");
  std::istringstream lines(text);
  std::string line;
  double last_t = 0.0;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    double t, x, y, z, qx, qy, qz, qw;
    ASSERT_TRUE(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw) << line;
    EXPECT_GT(t, last_t) << line;
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-6);
    EXPECT_LT(std::abs(x) + std::abs(y) + std::abs(z), 1.0);  // a static recording
    last_t = t;
    ++n;
  }
  EXPECT_EQ(n, first.odometry);
  EXPECT_GE(n, 50u);  // 200 Hz poses after the static initialisation (~0.5 s)
  EXPECT_NEAR(last_t, 1700000000.0 + 0.995, 0.11);
  const RunnerStats second = OfflineRunner(options).run();
  EXPECT_EQ(second.odometry, first.odometry);
  EXPECT_EQ(readFile(dir + "/trajectory.tum"), text);
  std::size_t files = 0;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
      files += name != "." && name != "..";
    }
    closedir(d);
  }
  EXPECT_EQ(files, 3u);  // trajectory.tum, map.pcd, stats.json
}

TEST(OfflineRunner, MissingTopicNamesTheTopicsInTheBag) {
  PWLIO_REQUIRE_REAL_CLIP(bag, "ouster/os0_32_1scan.bag");
  RunnerOptions options;
  options.bag_path = bag;
  options.output_dir = ::testing::TempDir() + "/pwlio_runner_missing";
  options.overrides = {"imu_topic=/os_cloud_node/imu"};  // lidar_topic stays /points
  const std::string error = runError(options);
  EXPECT_NE(error.find("lidar_topic '/points' is not in the bag"), std::string::npos) << error;
  EXPECT_NE(error.find("--set lidar_topic=/os_cloud_node/points"), std::string::npos);
  EXPECT_NE(error.find("/os_cloud_node/imu [sensor_msgs/Imu]"), std::string::npos);
  options.overrides = {"imu_topic=/os_cloud_node/points", "lidar_topic=/os_cloud_node/points"};
  EXPECT_NE(runError(options).find("carries sensor_msgs/PointCloud2, not sensor_msgs/Imu"),
            std::string::npos);
}

TEST(OfflineRunner, RealOusterBagClockMismatchAndReceiveTime) {
  PWLIO_REQUIRE_REAL_CLIP(bag, "ouster/os1_64_driver_2scans.bag");
  RunnerOptions options;
  options.bag_path = bag;
  options.output_dir = ::testing::TempDir() + "/pwlio_runner_os1";
  options.quiet = true;
  options.overrides = {"imu_topic=/os1_cloud_node/imu", "lidar_topic=/os1_cloud_node/points",
                       "init/static_duration=0.1"};
  const RunnerStats header = OfflineRunner(options).run();
  EXPECT_EQ(header.scans, 2u);
  EXPECT_EQ(header.imu_samples, 17u);
  EXPECT_NE(header.clock_message.find("time_source: receive"), std::string::npos);
  EXPECT_NE(readFile(options.output_dir + "/stats.json").find("clock mismatch"),
            std::string::npos);
  options.overrides.push_back("time_source=receive");
  const RunnerStats receive = OfflineRunner(options).run();
  EXPECT_TRUE(receive.clock_message.empty()) << receive.clock_message;
  EXPECT_EQ(receive.scans, 2u);
  EXPECT_EQ(receive.points, 91525u);  // valid returns of the two 64 x 2048 scans
}

}  // namespace
}  // namespace pointwise_lio::ros1
