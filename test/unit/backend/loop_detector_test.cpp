// LoopDetector on a synthetic town: a rectangular lap of keyframes (drifting odometry), then a
// revisit. Accepted loops must be true revisits with the right relative pose; a reverse revisit
// beyond the search radius is found by Scan Context; a path that never returns, or a "revisit"
// of a different town at the same odometry position, gives no loop.
#include "pointwise_lio/backend/loop_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "loop_detector_test_scene.hpp"
#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::backend {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// The rectangle [-30, 30] x [-20, 20] (200 m) at arc length s, with its heading.
Eigen::Isometry3d pathPose(double s, double lateral, double extra_yaw) {
  s = std::fmod(s, 200.0);
  Eigen::Vector2d p, dir;
  if (s < 60.0) {
    p = {-30.0 + s, -20.0}, dir = {1, 0};
  } else if (s < 100.0) {
    p = {30.0, -20.0 + (s - 60.0)}, dir = {0, 1};
  } else if (s < 160.0) {
    p = {30.0 - (s - 100.0), 20.0}, dir = {-1, 0};
  } else {
    p = {-30.0, 20.0 - (s - 160.0)}, dir = {0, -1};
  }
  p += lateral * Eigen::Vector2d(-dir.y(), dir.x());
  const double yaw = std::atan2(dir.y(), dir.x()) + extra_yaw + 0.1 * std::sin(0.3 * s);
  return test::pose(p.x(), p.y(), 1.5, yaw, 0.04 * std::sin(0.2 * s), 0.03 * std::cos(0.25 * s));
}

std::vector<Eigen::Vector2d> pathSamples() {
  std::vector<Eigen::Vector2d> out;
  for (double s = 0.0; s < 200.0; s += 1.0)
    out.push_back(pathPose(s, 0, 0).translation().head<2>());
  return out;
}

struct World {
  std::vector<Eigen::Vector3f> points;
  explicit World(unsigned seed) {
    const auto boxes = test::randomBoxes(seed, 45, 60.0, pathSamples(), 4.0);
    points = test::sampleScene(boxes, 65.0, 0.6, seed + 50);  // ~4000 points per view
  }
};

/// Keyframes, their true poses and their drifting odometry (= the corrected poses here).
struct KeyframeRun {
  std::vector<Keyframe> keyframes;
  std::vector<Eigen::Isometry3d> T_true, T_map_imu;

  void add(const World& world, const Eigen::Isometry3d& T_world_imu,
           const Eigen::Isometry3d& T_odom) {
    Keyframe kf;
    kf.id = static_cast<int>(keyframes.size());
    kf.t = 100.0 + kf.id;  // one keyframe per second
    kf.T_odom_imu = T_odom;
    kf.points_imu = test::viewFrom(world.points, T_world_imu, 30.0, 0.5, 0.02, 1000 + kf.id);
    keyframes.push_back(kf);
    T_true.push_back(T_world_imu);
    T_map_imu.push_back(T_odom);
  }
};

/// Odometry with a yaw drift of 1 deg / 100 m about the start and 1 % scale error.
Eigen::Isometry3d drifted(const Eigen::Isometry3d& T_true, double travelled_m) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(0.01 * kDeg * travelled_m, Eigen::Vector3d::UnitZ()).matrix();
  Eigen::Isometry3d T = D * T_true;
  T.translation() = D.linear() * (1.01 * T_true.translation());
  return T;
}

LoopConfig testConfig() {
  LoopConfig config;
  config.min_time_gap_s = 30.0;
  config.min_interval_s = 0.0;
  // Keyframes are 2 m apart here (the back-end's default is 1 m): +-5 keyframes is the same
  // +-10 m of path, within which a 1 % drift keeps the submap consistent to ~10 cm.
  config.submap_keyframes = 5;
  // The synthetic ground is sparse (1.2 m grid, few planes of 5 neighbours within 1 m): the
  // overall overlap of true loops is ~0.5 here; the structure overlap decides.
  config.min_overlap = 0.3;
  return config;
}

struct Outcome {
  std::vector<LoopClosure> loops;
  LoopDetectorStats stats;
};

Outcome detectAll(const KeyframeRun& run, const LoopConfig& config) {
  LoopDetector detector(config);
  Outcome out;
  std::vector<Keyframe> so_far;
  std::vector<Eigen::Isometry3d> poses_so_far;
  for (std::size_t i = 0; i < run.keyframes.size(); ++i) {
    so_far.push_back(run.keyframes[i]);
    poses_so_far.push_back(run.T_map_imu[i]);
    detector.addKeyframe(run.keyframes[i]);
    if (auto loop = detector.detect(so_far, poses_so_far)) out.loops.push_back(*loop);
  }
  out.stats = detector.stats();
  return out;
}

/// Every loop: a true revisit (the match's position, truly, within 12 m; ICP aligns to a submap
/// of +-10 keyframes, so the match need not be the nearest keyframe) with its relative pose
/// within 8 cm / 0.3 deg (the 1 % drift bends the submap by ~10 cm over its +-10 m).
void expectTrueLoops(const KeyframeRun& run, const Outcome& out, const LoopConfig& config) {
  for (const LoopClosure& loop : out.loops) {
    const Eigen::Isometry3d truth = run.T_true[loop.match_id].inverse() * run.T_true[loop.query_id];
    EXPECT_LT(truth.translation().norm(), 12.0) << loop.match_id << " " << loop.query_id;
    EXPECT_LT(test::translationError(loop.T_match_query, truth), 0.08) << loop.query_id;
    EXPECT_LT(test::rotationErrorDeg(loop.T_match_query, truth), 0.3) << loop.query_id;
    EXPECT_LE(loop.fitness_rmse_m, 0.1);
    EXPECT_GE(loop.overlap, config.min_overlap);
    EXPECT_GT(loop.information.diagonal().minCoeff(), 0.0);
  }
  EXPECT_EQ(out.stats.accepted, out.loops.size());
  EXPECT_EQ(out.stats.icp_runs, out.stats.accepted + out.stats.rejected_fitness +
                                    out.stats.rejected_structure + out.stats.rejected_correction);
}

/// A lap (100 keyframes 2 m apart) and then `revisits` keyframes of the start again, 0.5 m to
/// the side and offset by 1 m along the path.
KeyframeRun lapAndRevisit(const World& first, const World& second, int revisits, double extra_yaw,
                          const Eigen::Vector3d& odom_offset, double along = 1.0,
                          double lateral = 0.5) {
  KeyframeRun run;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d T = pathPose(2.0 * i, 0.0, 0.0);
    run.add(first, T, drifted(T, 2.0 * i));
  }
  for (int i = 0; i < revisits; ++i) {
    const Eigen::Isometry3d T = pathPose(along + 2.0 * i, lateral, extra_yaw);
    Eigen::Isometry3d odom = drifted(T, 200.0 + 2.0 * i);
    odom.translation() += odom_offset;
    run.add(second, T, odom);
  }
  return run;
}

TEST(LoopDetector, FindsTheRevisitWithItsRelativePose) {
  const World world(3);
  const KeyframeRun run = lapAndRevisit(world, world, 15, 0.0, Eigen::Vector3d::Zero());
  const LoopConfig config = testConfig();
  const Outcome out = detectAll(run, config);
  std::printf(
      "revisit: %zu loops of 15 revisits, %zu ICP runs, %zu radius / %zu SC candidates, "
      "%.1f ms per detect\n",
      out.loops.size(), out.stats.icp_runs, out.stats.candidates_radius,
      out.stats.candidates_scan_context, out.stats.total_detect_ms / out.stats.queries);
  EXPECT_EQ(out.stats.queries, run.keyframes.size());
  // The last keyframes of the lap (2..10 m before the start) are revisits already.
  std::size_t second_lap = 0;
  for (const LoopClosure& loop : out.loops) {
    EXPECT_GE(loop.query_id, 95);
    second_lap += loop.query_id >= 100;
  }
  EXPECT_GE(second_lap, 12u);
  expectTrueLoops(run, out, config);
}

TEST(LoopDetector, ScanContextFindsAReverseRevisitBeyondTheSearchRadius) {
  const World world(3);
  // Walking the start backwards (yaw + 180 deg), 0.3 m beside the first pass, with the
  // odometry 100 m off: no radius candidate; Scan Context's yaw gives ICP its initial rotation.
  // The synthetic views (no occlusion, random halves, sparse ground) make the descriptor
  // distance of the same place ~0.2: the threshold is 0.3 here.
  const KeyframeRun run =
      lapAndRevisit(world, world, 15, M_PI, Eigen::Vector3d(0.0, 100.0, 0.0), 0.0, 0.3);
  LoopConfig config = testConfig();
  config.descriptor.max_distance = 0.3;
  config.max_verifications = 2;  // that threshold lets many wrong places through: keep it fast
  config.max_correction_m = 150.0;
  const Outcome out = detectAll(run, config);
  std::printf("reverse: %zu loops of 15, %zu SC candidates\n", out.loops.size(),
              out.stats.candidates_scan_context);
  std::size_t reverse_loops = 0;
  for (const LoopClosure& loop : out.loops) {
    if (loop.query_id < 100) continue;  // the end of the first lap closes by radius
    EXPECT_EQ(loop.source, "scan_context");
    ++reverse_loops;
  }
  EXPECT_GE(reverse_loops, 5u);
  expectTrueLoops(run, out, config);
  // The same with max_correction below the 100 m offset: every verified match is rejected.
  config.max_correction_m = 50.0;
  const Outcome limited = detectAll(run, config);
  for (const LoopClosure& loop : limited.loops) EXPECT_LT(loop.query_id, 100);
  EXPECT_GE(limited.stats.rejected_correction, 5u);
}

TEST(LoopDetector, NoLoopWhenThePathNeverReturns) {
  const World world(3);
  KeyframeRun run;
  for (int i = 0; i < 80; ++i) {  // 160 m of the 200 m lap: ends 40 m from the start
    const Eigen::Isometry3d T = pathPose(2.0 * i, 0.0, 0.0);
    run.add(world, T, drifted(T, 2.0 * i));
  }
  const Outcome out = detectAll(run, testConfig());
  EXPECT_TRUE(out.loops.empty());
  EXPECT_EQ(out.stats.accepted, 0u);
}

TEST(LoopDetector, ADifferentPlaceAtTheSameOdometryPositionIsRejected) {
  // The "revisit" is in another town: the radius search proposes the old keyframes, ICP must
  // refuse them (and Scan Context must not match them either).
  const KeyframeRun run = lapAndRevisit(World(3), World(11), 15, 0.0, Eigen::Vector3d::Zero());
  const Outcome out = detectAll(run, testConfig());
  std::printf("different town: %zu ICP runs, %zu rejected\n", out.stats.icp_runs,
              out.stats.rejected_fitness);
  EXPECT_GE(out.stats.icp_runs, 15u);
  // The end of the first lap (in the first town) closes with its start; nothing later.
  for (const LoopClosure& loop : out.loops) EXPECT_LT(loop.query_id, 100);
}

TEST(LoopDetector, MinIntervalAndDisableAndReset) {
  const World world(3);
  const KeyframeRun run = lapAndRevisit(world, world, 10, 0.0, Eigen::Vector3d::Zero());
  LoopConfig config = testConfig();
  config.min_interval_s = 3.0;  // keyframes are 1 s apart: at most every third one
  const Outcome spaced = detectAll(run, config);
  EXPECT_GE(spaced.loops.size(), 2u);
  EXPECT_LE(spaced.loops.size(), 6u);  // 15 revisiting keyframes (95..109) / 3
  EXPECT_GT(spaced.stats.skipped_interval, 0u);
  for (std::size_t i = 1; i < spaced.loops.size(); ++i) {
    EXPECT_GE(spaced.loops[i].query_id - spaced.loops[i - 1].query_id, 3);
  }
  config.enable = false;
  EXPECT_TRUE(detectAll(run, config).loops.empty());
  LoopDetector detector(testConfig());
  detector.addKeyframe(run.keyframes[0]);
  detector.reset();
  EXPECT_FALSE(detector.detect(run.keyframes, run.T_map_imu).has_value());
  EXPECT_EQ(detector.stats().queries, 0u);
}

TEST(LoopDetector, ValidateNamesTheParameter) {
  EXPECT_NO_THROW(LoopConfig{}.validate());
  LoopConfig bad;
  bad.min_overlap = 0.0;
  EXPECT_THROW(LoopDetector{bad}, core::ConfigError);
  bad = LoopConfig{};
  bad.icp.knn = 1;
  EXPECT_THROW(bad.validate(), core::ConfigError);
  bad = LoopConfig{};
  bad.descriptor.sectors = 0;
  try {
    bad.validate();
    FAIL() << "sectors 0 accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sectors"), std::string::npos);
  }
}

}  // namespace
}  // namespace pointwise_lio::backend
