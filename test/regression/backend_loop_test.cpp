// Loop closure end to end (issue 8), ROS-free: core::Pipeline + backend::Backend (threaded =
// false, deterministic) on the simulated park (a ~650 m road, sparse trees and posts away from
// the depot at the start, VLP-16 with the shipped velodyne_vlp16.yaml), where the odometry
// drifts by metres. Each recording is streamed into the pipeline (no scan stored).
//  - long_loop (one lap, then the first ~130 m again): the back-end's corrected trajectory has
//    a much smaller drift between the two visits of the same place (revisit error) and a
//    smaller ATE than the odometry, and an end-point error no larger;
//  - long_open (0.7 of the road, never back at a place it passed): no loop is accepted and
//    the corrected trajectory is no worse than the odometry.
#include <gtest/gtest.h>

#include "pointwise_lio/backend/backend.hpp"
#include "setup_config.hpp"
#include "stream_run.hpp"

namespace pointwise_lio::regression {
namespace {

struct BackendRun {
  RunScore odometry;   ///< the pipeline's own trajectory
  RunScore corrected;  ///< every odometry pose corrected by the back-end at the end
  LoopFigures odometry_loop, corrected_loop;
  backend::BackendStats stats;
};

sim::SimConfig parkConfig(const std::string& trajectory, double duration_s) {
  sim::SimConfig sc;
  sc.scene = "park";
  sc.trajectory = trajectory;
  sc.lidar = "velodyne_vlp16";
  sc.duration_s = duration_s;
  sc.seed = regressionSeed();
  return sc;
}

BackendRun runWithBackend(const sim::SimConfig& sc) {
  backend::BackendConfig config;
  config.enable = true;
  config.threaded = false;
  backend::Backend be(config);
  const StreamedRun run = runPipelineStreamed(
      sc, [](const sim::Recording& rec) { return setupConfig("velodyne_vlp16", rec); },
      [&](const core::ProcessOutput& out) { be.add(out); });
  BackendRun out;
  out.odometry = run.score;
  out.stats = be.stats();
  std::vector<core::Odometry> corrected = run.odometry;
  for (core::Odometry& o : corrected) {
    Eigen::Isometry3d T_odom_imu = Eigen::Isometry3d::Identity();
    T_odom_imu.linear() = o.q_world_imu.toRotationMatrix();
    T_odom_imu.translation() = o.p_world_imu;
    const Eigen::Isometry3d T_map_imu = be.correct(o.t, T_odom_imu);
    o.q_world_imu = Eigen::Quaterniond(T_map_imu.linear());
    o.p_world_imu = T_map_imu.translation();
  }
  std::vector<std::pair<double, double>> odom_errors, corrected_errors;
  RunScore unused;
  scoreTrajectory(run.recording.ground_truth, run.odometry, unused, &odom_errors);
  scoreTrajectory(run.recording.ground_truth, corrected, out.corrected, &corrected_errors);
  out.odometry_loop = loopFigures(run.recording, odom_errors, run.odometry);
  out.corrected_loop = loopFigures(run.recording, corrected_errors, corrected);
  return out;
}

void printRun(const char* name, const BackendRun& r) {
  std::printf(
      "[figures] %s seed %llu: path %.0f m; odometry end %.3f m, at the return %.3f m, revisit "
      "%.3f m, ATE %.3f m; corrected end %.3f m, at the return %.3f m, revisit %.3f m, ATE %.3f "
      "m; %zu keyframes, %zu loops accepted (%zu ICP runs), %zu optimisations; %.1f cpu s\n",
      name, static_cast<unsigned long long>(regressionSeed()), r.odometry_loop.path_length_m,
      r.odometry.final_error_m, r.odometry_loop.return_error_m, r.odometry_loop.revisit_error_m,
      r.odometry.ate_m, r.corrected.final_error_m, r.corrected_loop.return_error_m,
      r.corrected_loop.revisit_error_m, r.corrected.ate_m, r.stats.keyframes,
      r.stats.loops_accepted, r.stats.loop.icp_runs, r.stats.optimizations, r.odometry.cpu_s_total);
}

TEST(RegressionBackendLoop, LoopClosureCutsTheDriftBetweenVisits) {
  const BackendRun r = runWithBackend(parkConfig("long_loop", 180.0));
  printRun("park long_loop 180 s", r);
  // Measured on the simulator's realistic defaults, the estimator given the shipped config and what a user
  // knows, seed 1: odometry revisit 0.216 m, ATE 0.137 m, end 0.84 m; corrected
  // revisit 0.027 m, ATE 0.095 m, end 0.74 m; 16 loops. On the old quiet simulator
  // (PWLIO_REGRESSION_SEED 1 / 2 / 3): odometry revisit 0.166 / 0.266 / 0.169 m,
  // ATE 0.077 / 0.139 / 0.078 m, end 0.22 / 0.70 / 0.29 m; corrected revisit 0.004 /
  // 0.018 / 0.006 m, ATE 0.014 / 0.053 / 0.014 m, end 0.15 / 0.66 / 0.24 m; 16 / 16 / 16 loops
  // (before the static start estimated the accel bias along gravity, docs/ESTIMATOR.md: odometry
  // end 1.64 / 3.18 / 0.30 m, corrected 1.61 / 2.38 / 0.24 m). What is left of the end-point
  // error is mostly a tilt of the whole odom frame about the start, which loop closure cannot
  // observe: the revisit error (end pose against the first-pass pose at the same place) is what
  // it must cut.
  ASSERT_GE(r.odometry.scans, 1790u);
  EXPECT_GT(r.odometry_loop.path_length_m, 700.0);
  ASSERT_GT(r.odometry_loop.revisit_error_m, 0.08)
      << "the odometry must drift between the two visits for this test to mean anything";
  EXPECT_GE(r.stats.loops_accepted, 5u) << "the re-driven part revisits ~130 m of the start";
  EXPECT_GE(r.corrected_loop.revisit_error_m, 0.0);
  EXPECT_LT(r.corrected_loop.revisit_error_m, 0.4 * r.odometry_loop.revisit_error_m)
      << "loop closure must cut the drift between the visits by a clear factor";
  EXPECT_LT(r.corrected_loop.revisit_error_m, 0.054);
  EXPECT_LT(r.corrected.ate_m, 0.8 * r.odometry.ate_m);
  EXPECT_LT(r.corrected.final_error_m, r.odometry.final_error_m + 0.05);
}

TEST(RegressionBackendLoop, NoLoopOnAPathThatNeverRevisits) {
  const BackendRun r = runWithBackend(parkConfig("long_open", 110.0));
  printRun("park long_open 110 s", r);
  ASSERT_GE(r.odometry.scans, 1090u);
  EXPECT_GT(r.odometry_loop.path_length_m, 400.0);
  EXPECT_GT(r.stats.keyframes, 100u);
  EXPECT_EQ(r.stats.loops_accepted, 0u) << "a loop on a path that never revisits is false";
  // Without loops the graph holds odometry edges only: the correction must stay ~identity.
  EXPECT_LT(std::abs(r.corrected.final_error_m - r.odometry.final_error_m), 0.05);
}

}  // namespace
}  // namespace pointwise_lio::regression
