// Backend on hand-made ProcessOutputs (backend_scene.hpp): keyframe spacing, identity
// correction without loops, a drifted lap corrected by its loop, threaded == unthreaded,
// reset and the config checks (GPS and the math: backend_gps_test.cpp).
#include "pointwise_lio/backend/backend.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "backend_scene.hpp"

namespace pointwise_lio::backend {
namespace {

using test::radiusOnly;
using test::scene;
using test::testConfig;

void feed(Backend& backend, const test::SyntheticRun& run) {
  for (const core::ProcessOutput& out : run.outputs) backend.add(out);
  backend.waitIdle();
}

/// Position errors of the corrected keyframes and of the odometry at the last keyframe.
struct Errors {
  double corrected_last = 0.0, odometry_last = 0.0, corrected_max = 0.0, corrected_rms = 0.0;
};

Errors errors(const Backend& backend, const test::SyntheticRun& run) {
  Errors e;
  for (const CorrectedPose& kf : backend.keyframePoses()) {
    const std::size_t k = test::sampleAt(run, kf.t);
    const Eigen::Vector3d p_true = run.T_true[k].translation();
    e.corrected_last = (kf.T_map_imu.translation() - p_true).norm();
    e.odometry_last = (run.T_odom[k].translation() - p_true).norm();
    e.corrected_max = std::max(e.corrected_max, e.corrected_last);
    e.corrected_rms += e.corrected_last * e.corrected_last;
  }
  e.corrected_rms =
      std::sqrt(e.corrected_rms / std::max<std::size_t>(1, backend.keyframePoses().size()));
  return e;
}

TEST(Backend, KeyframesAtTheConfiguredSpacingAndNoCorrectionWithoutLoops) {
  const test::SyntheticRun run = test::makeRun(scene(), 20.0, 0.0, /*straight=*/true);
  Backend backend(testConfig(false));
  feed(backend, run);
  const auto poses = backend.keyframePoses();
  // 30 m at 1.5 m/s, a keyframe every >= 1 m, scans every 0.15 m: 30 / 1.05 .. 30 / 1.0.
  ASSERT_GE(poses.size(), 28u);
  ASSERT_LE(poses.size(), 31u);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double d =
        (poses[i].T_map_imu.translation() - poses[i - 1].T_map_imu.translation()).norm();
    EXPECT_GE(d, 1.0 - 1e-9);
    EXPECT_LT(d, 1.16);
    EXPECT_EQ(poses[i].id, int(i));
  }
  EXPECT_TRUE(backend.T_map_odom().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_TRUE(backend.loops().empty());
  const BackendStats s = backend.stats();
  EXPECT_EQ(s.keyframes, poses.size());
  EXPECT_EQ(s.loops_accepted, 0u);
  EXPECT_GT(s.keyframe_points, 1000u * poses.size());
  EXPECT_LE(s.keyframe_points, 6000u * poses.size());
  // correct() of an odometry pose is the pose itself.
  const Eigen::Isometry3d T = run.T_odom[300];
  EXPECT_TRUE(backend.correct(run.t[300], T).isApprox(T, 1e-12));
}

TEST(Backend, DriftedLapIsCorrectedByItsLoop) {
  // 0.05 deg/s of yaw drift over an 80 s lap of 15 m radius (1.2 laps).
  const test::SyntheticRun run = test::makeRun(scene(), 80.0, 0.05);
  Backend backend(testConfig(false));
  feed(backend, run);
  const Errors e = errors(backend, run);
  const BackendStats s = backend.stats();
  std::printf(
      "[figures] drifted lap: %zu keyframes, %zu loops, odometry error %.3f m, "
      "corrected %.3f m (max %.3f m), %zu optimisations, last solve %.1f ms\n",
      s.keyframes, s.loops_accepted, e.odometry_last, e.corrected_last, e.corrected_max,
      s.optimizations, s.last_solve_ms);
  std::printf(
      "[figures] loop search: %zu queries, %zu radius + %zu Scan Context candidates, "
      "%zu ICP runs, %zu rejected (fitness), %zu rejected (correction), %.0f ms total\n",
      s.loop.queries, s.loop.candidates_radius, s.loop.candidates_scan_context, s.loop.icp_runs,
      s.loop.rejected_fitness, s.loop.rejected_correction, s.loop.total_detect_ms);
  ASSERT_GE(s.loops_accepted, 1u);
  EXPECT_GT(e.odometry_last, 0.5) << "the test needs drift";
  EXPECT_LT(e.corrected_last, 0.25 * e.odometry_last);
  EXPECT_FALSE(backend.T_map_odom().isApprox(Eigen::Isometry3d::Identity(), 1e-6));
  // The correction applied to the latest odometry pose gives the latest corrected pose.
  const CorrectedPose last = backend.keyframePoses().back();
  const std::size_t k = test::sampleAt(run, last.t);
  EXPECT_TRUE(backend.correct(last.t, run.T_odom[k]).isApprox(last.T_map_imu, 1e-9));
  for (const LoopClosure& loop : backend.loops()) {
    EXPECT_LT(loop.match_id, loop.query_id);
    EXPECT_LE(loop.fitness_rmse_m, backend.config().loop.max_fitness_rmse_m);
  }
  // The global map: corrected clouds, thinned to the voxel.
  const auto map = backend.globalMap();
  EXPECT_GT(map.size(), 10000u);
  EXPECT_LT(map.size(), s.keyframe_points);
}

TEST(Backend, ThreadedGivesTheSameAnswerOnceIdle) {
  const test::SyntheticRun run = test::makeRun(scene(), 80.0, 0.05);
  Backend direct(radiusOnly(false)), threaded(radiusOnly(true));
  feed(direct, run);
  feed(threaded, run);
  const auto a = direct.keyframePoses(), b = threaded.keyframePoses();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].T_map_imu.isApprox(b[i].T_map_imu, 1e-9)) << "keyframe " << i;
  }
  EXPECT_EQ(direct.loops().size(), threaded.loops().size());
  EXPECT_GE(threaded.stats().loops_accepted, 1u);
  EXPECT_TRUE(direct.T_map_odom().isApprox(threaded.T_map_odom(), 1e-9));
}

TEST(Backend, ResetClearsEverythingAndTheNextRunIsTheSame) {
  const test::SyntheticRun run = test::makeRun(scene(), 80.0, 0.05);
  Backend backend(radiusOnly(true));
  feed(backend, run);
  const auto first = backend.keyframePoses();
  ASSERT_GE(backend.stats().loops_accepted, 1u);
  backend.reset();
  EXPECT_TRUE(backend.keyframePoses().empty());
  EXPECT_TRUE(backend.loops().empty());
  EXPECT_TRUE(backend.globalMap().empty());
  EXPECT_TRUE(backend.T_map_odom().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_EQ(backend.stats().keyframes, 0u);
  EXPECT_EQ(backend.stats().keyframe_points, 0u);
  feed(backend, run);
  const auto second = backend.keyframePoses();
  ASSERT_EQ(first.size(), second.size());
  EXPECT_TRUE(first.back().T_map_imu.isApprox(second.back().T_map_imu, 1e-9));
}

TEST(BackendConfig, ValidateNamesTheParameter) {
  BackendConfig c;
  EXPECT_NO_THROW(c.validate());
  c.gps.lever_arm = {0.0, 1.0};
  try {
    Backend backend(c);
    FAIL() << "a 2-value lever arm accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("backend/gps/lever_arm"), std::string::npos);
  }
  c = BackendConfig();
  c.global_map_voxel_m = -1;
  EXPECT_THROW(c.validate(), core::ConfigError);
  c = BackendConfig();
  c.keyframe.distance_m = 0;
  EXPECT_THROW(c.validate(), core::ConfigError);
  c = BackendConfig();
  c.gps.max_horizontal_sigma_m = 0;
  EXPECT_THROW(c.validate(), core::ConfigError);
}

}  // namespace
}  // namespace pointwise_lio::backend
