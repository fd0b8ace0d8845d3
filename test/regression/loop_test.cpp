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
  // Measured (seeds 1 / 2 / 3, PWLIO_REGRESSION_SEED): ATE 7.1 / 14.5 / 7.4 mm, max 16.4 / 23.9 /
  // 15.1 mm, end-to-start gap 11.7 / 22.0 / 10.6 mm over 304 m; 4725 fused points per scan.
  EXPECT_GE(s.scans, 1198u);
  EXPECT_GT(s.points_fused, 2000u * s.scans);  // a collapse, not tuning
  EXPECT_LT(s.ate_m, 0.03) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.05);
  EXPECT_LT(s.final_error_m, 0.05) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
