// TUM and PCD writers: round trips (PCL loads the PCD), atomic replacement, clear errors.
#include "pointwise_lio/ros/file_io.hpp"

#include <dirent.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

namespace pointwise_lio::ros1 {
namespace {

std::string tempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/pwlio_file_io_" + name;
  makeDirectories(dir);
  return dir;
}

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    closedir(d);
  }
  return names;
}

TEST(FileIo, TumRoundTrip) {
  std::vector<core::Odometry> poses;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    core::Odometry o;
    o.t = 1588075038.0 + i * 0.005;
    o.p_world_imu = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 100.0;
    o.q_world_imu = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    poses.push_back(o);
  }
  const std::string path = tempDir("tum") + "/trajectory.tum";
  writeTum(path, poses);
  std::ifstream in(path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double t, x, y, z, qx, qy, qz, qw;
    ASSERT_TRUE(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw) << line;
    const auto& o = poses[n++];
    EXPECT_NEAR(t, o.t, 1e-6);  // 9 decimals, but double at 1.6e9 s holds ~0.2 us
    EXPECT_NEAR(x, o.p_world_imu.x(), 1e-6);
    EXPECT_NEAR(z, o.p_world_imu.z(), 1e-6);
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    EXPECT_NEAR(std::abs(q.dot(o.q_world_imu)), 1.0, 1e-8);
  }
  EXPECT_EQ(n, poses.size());
}

TEST(FileIo, PcdLoadsInPcl) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 1234; ++i) points.emplace_back(0.5f * i, -0.25f * i, 1e-3f * i * i);
  const std::string path = tempDir("pcd") + "/map.pcd";
  writePcd(path, points);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  ASSERT_EQ(cloud.size(), points.size());
  EXPECT_EQ(cloud.width, points.size());
  EXPECT_EQ(cloud.height, 1u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(cloud[i].getVector3fMap(), points[i]) << i;
  }
  // An empty map is still a valid file.
  writePcd(path, {});
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  EXPECT_EQ(cloud.size(), 0u);
}

TEST(FileIo, AtomicReplaceLeavesNoTemporaryFiles) {
  const std::string dir = tempDir("atomic");
  const std::string path = dir + "/stats.json";
  writeTextFile(path, "old");
  writeTextFile(path, "{\"new\": true}\n");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "{\"new\": true}\n");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"stats.json"});
}

TEST(FileIo, ErrorsNameThePath) {
  try {
    writeTum("/nonexistent_dir_pwlio/trajectory.tum", std::vector<TumPose>{});
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_pwlio/trajectory.tum"),
              std::string::npos);
  }
  const std::string dir = tempDir("notdir");
  writeTextFile(dir + "/file", "x");
  EXPECT_THROW(makeDirectories(dir + "/file"), std::runtime_error);
  EXPECT_NO_THROW(makeDirectories(dir + "/a/b/c"));
  EXPECT_THROW(TumStreamWriter("/nonexistent_dir_pwlio/trajectory.tum"), std::runtime_error);
}

std::vector<core::Odometry> randomPoses(std::size_t count) {
  std::vector<core::Odometry> poses;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < count; ++i) {
    core::Odometry o;
    o.t = 1700000000.0 + 0.005 * static_cast<double>(i);
    o.p_world_imu = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 300.0;
    o.q_world_imu = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng));  // not normalised
    poses.push_back(o);
  }
  return poses;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The streamed file is byte for byte what writeTum writes from the whole vector (over several
// 64 KiB buffer flushes), and the compact TumPose copy writes the same text too.
TEST(FileIo, StreamedTumEqualsWriteTum) {
  const std::vector<core::Odometry> poses = randomPoses(3000);  // ~280 KB of text
  const std::string dir = tempDir("stream");
  writeTum(dir + "/reference.tum", poses);
  std::vector<TumPose> compact;
  for (const auto& o : poses) compact.push_back(toTumPose(o));
  writeTum(dir + "/compact.tum", compact);
  {
    TumStreamWriter writer(dir + "/streamed.tum");
    for (const auto& o : poses) writer.add(o);
    EXPECT_EQ(writer.lines(), poses.size());
    writer.commit();
    EXPECT_THROW(writer.add(poses[0]), std::runtime_error);
  }
  const std::string reference = readAll(dir + "/reference.tum");
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), 3000);
  EXPECT_GT(reference.size(), 200000u);
  EXPECT_EQ(readAll(dir + "/streamed.tum"), reference);
  EXPECT_EQ(readAll(dir + "/compact.tum"), reference);
  EXPECT_EQ(sizeof(TumPose), 64u);
  std::vector<std::string> names = listDir(dir);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"compact.tum", "reference.tum", "streamed.tum"}));
}

// A run that ends without commit() (an exception, a failed write) keeps the previous complete
// file and leaves no temporary file behind; while running, only the temporary file grows.
TEST(FileIo, UncommittedStreamKeepsThePreviousFile) {
  const std::string dir = tempDir("stream_abort");
  const std::string path = dir + "/trajectory.tum";
  writeTextFile(path, "previous\n");
  const std::vector<core::Odometry> poses = randomPoses(2000);
  std::string tmp;
  {
    TumStreamWriter writer(path);
    tmp = writer.temporaryPath();
    for (const auto& o : poses) writer.add(o);
    EXPECT_EQ(readAll(path), "previous\n");
    EXPECT_GT(readAll(tmp).size(), 65536u);  // the full buffers already went to disk
    EXPECT_EQ(tmp.rfind(path + ".tmp.", 0), 0u);
  }
  EXPECT_EQ(readAll(path), "previous\n");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"trajectory.tum"});
}

std::size_t residentKb() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4;  // 4 KiB pages
}

// The node's trajectory spool: the copy is byte for byte writeTum's text, no file is visible in
// the spool's folder (it is anonymous), and a size taken at a flush copies exactly those lines
// while more are appended.
TEST(FileIo, TrajectorySpoolCopiesAreCompleteAndAnonymous) {
  const std::vector<core::Odometry> poses = randomPoses(3000);
  const std::string dir = tempDir("spool");
  writeTum(dir + "/reference.tum", poses);
  TrajectorySpool spool(dir);
  EXPECT_EQ(spool.directory(), dir);
  for (std::size_t i = 0; i < 1000; ++i) spool.add(toTumPose(poses[i]));
  spool.flush();
  const std::uint64_t first_bytes = spool.bytes();
  for (std::size_t i = 1000; i < poses.size(); ++i) spool.add(toTumPose(poses[i]));
  spool.copyTo(dir + "/first.tum", first_bytes);  // lines added since are not in it
  spool.flush();
  spool.copyTo(dir + "/all.tum", spool.bytes());
  EXPECT_EQ(spool.lines(), poses.size());
  const std::string reference = readAll(dir + "/reference.tum");
  EXPECT_EQ(readAll(dir + "/all.tum"), reference);
  const std::string first = readAll(dir + "/first.tum");
  EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 1000);
  EXPECT_EQ(reference.compare(0, first.size(), first), 0);
  std::vector<std::string> names = listDir(dir);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"all.tum", "first.tum", "reference.tum"}));
  EXPECT_THROW(TrajectorySpool(dir + "/missing/folder"), std::runtime_error);
}

// Memory stays at the write buffer however long the run: 300 000 poses (25 min at 200 Hz) would
// take 19 MB as TumPose vector, the spool needs its 64 KiB buffer.
TEST(FileIo, TrajectorySpoolMemoryIsConstant) {
  TrajectorySpool spool(tempDir("spool_memory"));
  const std::vector<core::Odometry> poses = randomPoses(1000);
  for (std::size_t i = 0; i < 1000; ++i) spool.add(toTumPose(poses[i]));
  const std::size_t before_kb = residentKb();
  for (std::size_t i = 0; i < 300000; ++i) spool.add(toTumPose(poses[i % poses.size()]));
  const std::size_t after_kb = residentKb();
  std::printf("RSS %zu kB -> %zu kB after 300000 poses (%.1f MB on disk)\n", before_kb, after_kb,
              spool.bytes() / 1e6);
  EXPECT_LT(after_kb, before_kb + 2048);
  EXPECT_GT(spool.bytes(), 300000u * 60);
}

}  // namespace
}  // namespace pointwise_lio::ros1
