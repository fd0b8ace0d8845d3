// Loop: one 304 m lap of the simulated campus with an Ouster OS1-64 (512 x 10 Hz) in 120 s
// (2.5 m/s), ending exactly at the start pose, so the unaligned final error is the loop-closure
// gap the odometry leaves (no loop closure here). Shipped config/ouster_os1.yaml merged with
// the recording's parameters (setup_config.hpp).
#include <gtest/gtest.h>

#include "setup_config.hpp"
#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

TEST(RegressionLoop, Os1_64CampusLapEndsWhereItStarted) {
  sim::SimConfig sc;
  sc.scene = "campus";
  sc.trajectory = "loop";
  sc.lidar = "ouster_os1_64";
  sc.lidar_columns = 512;
  sc.duration_s = 120.0;
  sc.seed = regressionSeed();
  const sim::Recording rec = sim::simulate(sc);
  const auto& gt = rec.ground_truth;
  ASSERT_LT((gt.back().p_world_imu - gt.front().p_world_imu).norm(), 1e-6) << "a closed lap";
  const RunScore s = runPipeline(rec, setupConfig("ouster_os1", rec));
  printScore("loop 120 s", s);
  // Measured on the simulator's realistic defaults (beam and range calibration errors, nominal
  // extrinsic 0.5 deg / 1 cm off, LiDAR 3 ms late, handheld IMU, clutter, movers; the estimator
  // gets the shipped config and what a user knows), seed 1: ATE 41.7 mm, max 56.4 mm,
  // end-to-start gap 19.3 mm over 304 m; 2802 fused points per scan (with the 0.5 m map voxel of
  // before: 44.2 / 65.4 / 16.8 mm). Thresholds within 2x.
  EXPECT_GE(s.scans, 1198u);
  EXPECT_GT(s.points_fused, 2000u * s.scans);  // a collapse, not tuning
  EXPECT_LT(s.ate_m, 0.08) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.11);
  EXPECT_LT(s.final_error_m, 0.033) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
