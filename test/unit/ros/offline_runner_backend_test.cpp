// Offline runner with the back-end (backend/enable: true) on the synthetic recording of the
// node's rostests (test/ros/synthetic_bag.hpp: 8 s in a room, ~3.7 m of motion, no revisit):
// the extra outputs exist and agree with the odometry (no loop, no GPS: corrected = odometry),
// the existing outputs do not change, two runs give the same bytes, and the bag's NavSatFix
// messages are read, converted and counted (NO_FIX ignored, a NaN latitude refused by name).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../../ros/synthetic_bag.hpp"
#include "../../ros/test_helpers.hpp"
#include "pointwise_lio/ros/offline_runner.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::string& syntheticBag(bool gps) {
  static const std::string plain = [] {
    const std::string path = ::testing::TempDir() + "/pwlio_backend_synthetic.bag";
    test::writeSyntheticBag(path, {});
    return path;
  }();
  static const std::string with_gps = [] {
    const std::string path = ::testing::TempDir() + "/pwlio_backend_synthetic_gps.bag";
    test::BagOptions options;
    options.gps = true;
    test::writeSyntheticBag(path, options);
    return path;
  }();
  return gps ? with_gps : plain;
}

RunnerOptions options(const std::string& dir, std::vector<std::string> overrides,
                      bool gps = false) {
  RunnerOptions o;
  o.bag_path = syntheticBag(gps);
  o.config_files = {std::string(PWLIO_SOURCE_DIR) + "/test/ros/synthetic.yaml"};
  o.output_dir = ::testing::TempDir() + "/" + dir;
  o.overrides = std::move(overrides);
  o.quiet = true;
  return o;
}

std::vector<test::TumPose> readTum(const std::string& path) {
  std::string error;
  std::vector<test::TumPose> poses = test::readTum(path, error);
  EXPECT_TRUE(error.empty()) << error;
  return poses;
}

TEST(OfflineRunnerBackend, CorrectedOutputsAgreeWithTheOdometryWithoutLoops) {
  const RunnerOptions off = options("pwlio_backend_off", {});
  const RunnerStats plain = OfflineRunner(off).run();
  EXPECT_FALSE(plain.backend_enabled);
  EXPECT_FALSE(std::ifstream(off.output_dir + "/trajectory_corrected.tum").good());
  EXPECT_EQ(readFile(off.output_dir + "/stats.json").find("\"backend\""), std::string::npos);

  const RunnerOptions on = options("pwlio_backend_on", {"backend/enable=true"});
  const RunnerStats stats = OfflineRunner(on).run();
  ASSERT_TRUE(stats.backend_enabled);
  // The existing outputs do not change with the back-end on.
  EXPECT_EQ(readFile(on.output_dir + "/trajectory.tum"),
            readFile(off.output_dir + "/trajectory.tum"));
  EXPECT_EQ(stats.odometry, plain.odometry);

  // ~3.7 m of motion with keyframes every backend/keyframe/distance = 1 m (and 15 deg).
  const RunnerBackendStats& b = stats.backend;
  std::printf("back-end: %zu keyframes, %zu points, %zu loops, %zu optimisations, %.1f ms\n",
              b.keyframes, b.keyframe_points, b.loops, b.optimizations, b.backend_ms);
  EXPECT_GE(b.keyframes, 4u);
  EXPECT_LE(b.keyframes, 40u);
  EXPECT_GT(b.keyframe_points, 100u * b.keyframes);
  EXPECT_EQ(b.loops, 0u);  // no place is revisited after backend/loop/min_time_gap = 30 s
  EXPECT_EQ(b.resets, 0u);

  // Corrected trajectory: every odometry pose, and without a loop the same poses.
  const auto odometry = readTum(on.output_dir + "/trajectory.tum");
  const auto corrected = readTum(on.output_dir + "/trajectory_corrected.tum");
  ASSERT_EQ(corrected.size(), odometry.size());
  EXPECT_EQ(b.corrected_poses, odometry.size());
  double max_dp = 0.0, max_dq = 0.0;
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    const auto& o = odometry[i];
    const auto& c = corrected[i];
    ASSERT_DOUBLE_EQ(c.t, o.t) << i;
    max_dp = std::max({max_dp, std::abs(c.x - o.x), std::abs(c.y - o.y), std::abs(c.z - o.z)});
    const double dot = c.qx * o.qx + c.qy * o.qy + c.qz * o.qz + c.qw * o.qw;
    max_dq = std::max(max_dq, 1.0 - std::abs(dot));
  }
  EXPECT_LT(max_dp, 1e-4);
  EXPECT_LT(max_dq, 1e-8);
  EXPECT_LT(b.max_correction_m, 1e-4);

  // Global map: the keyframes' points, thinned to backend/global_map_voxel.
  const test::PcdInfo map = test::readPcd(on.output_dir + "/map_global.pcd");
  EXPECT_TRUE(map.ok) << map.error;
  EXPECT_GT(map.points, 1000);
  EXPECT_LE(static_cast<std::size_t>(map.points), b.keyframe_points);
  EXPECT_EQ(readFile(on.output_dir + "/loops.csv"),
            "match_id,query_id,fitness_rmse_m,overlap,source,query_time_s\n");
  const std::string json = readFile(on.output_dir + "/stats.json");
  EXPECT_NE(json.find("\"backend\": {\"keyframes\": " + std::to_string(b.keyframes) + ","),
            std::string::npos)
      << json;

  // Synchronous back-end: a second run writes the same bytes.
  const std::string first_map = readFile(on.output_dir + "/map_global.pcd");
  const std::string first_corrected = readFile(on.output_dir + "/trajectory_corrected.tum");
  OfflineRunner(on).run();
  EXPECT_EQ(readFile(on.output_dir + "/map_global.pcd"), first_map);
  EXPECT_EQ(readFile(on.output_dir + "/trajectory_corrected.tum"), first_corrected);
}

TEST(OfflineRunnerBackend, ReadsGpsFromTheBag) {
  const RunnerOptions gps = options(
      "pwlio_backend_gps",
      {"backend/enable=true", "backend/gps/enable=true", "backend/gps/min_alignment_distance=2"},
      true);
  const RunnerStats stats = OfflineRunner(gps).run();
  const RunnerBackendStats& b = stats.backend;
  std::printf(
      "GPS: %zu messages, %zu used, %zu rejected, %zu refused, %zu no fix; largest "
      "correction %.3f m\n",
      b.gps_messages, b.gps_used, b.gps_rejected, b.gps_refused, b.gps_no_fix, b.max_correction_m);
  EXPECT_EQ(b.gps_messages, 40u);  // 5 Hz over 8 s
  EXPECT_EQ(b.gps_no_fix, 1u);
  EXPECT_EQ(b.gps_refused, 1u);
  bool named = false;
  for (const std::string& warning : stats.warnings) {
    named |= warning.find("GPS fix on /gps/fix refused: latitude = nan") != std::string::npos;
  }
  EXPECT_TRUE(named) << "no warning names the NaN latitude";
  EXPECT_GT(b.gps_used, 0u);
  EXPECT_LE(b.gps_used + b.gps_rejected, b.gps_messages - 2);
  // Fixes of the true position (2 cm noise) agree with the odometry (~2 cm): a small correction.
  EXPECT_LT(b.max_correction_m, 0.05);

  // backend/gps/enable with a bag without fixes: the topic is named.
  RunnerOptions missing = gps;
  missing.bag_path = syntheticBag(false);
  std::string error;
  try {
    OfflineRunner(missing).run();
  } catch (const std::exception& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("node/gps_topic '/gps/fix' is not in the bag"), std::string::npos) << error;
}

}  // namespace
}  // namespace pointwise_lio::ros1
