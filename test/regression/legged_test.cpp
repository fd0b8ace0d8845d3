// Spot-like legged robot: a trotting VLP-16 (16 rings, 10 Hz) with a 200 Hz IMU in the
// simulated warehouse (gait bounce and 19-33 Hz body vibration on the IMU), run with the shipped
// config/spot_vlp16_vectornav.yaml merged with the recording's parameters (setup_config.hpp).
#include <gtest/gtest.h>

#include "setup_config.hpp"
#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

TEST(RegressionLegged, Vlp16WarehouseThirtySeconds) {
  sim::SimConfig sc;
  sc.scene = "warehouse";
  sc.trajectory = "legged";
  sc.lidar = "velodyne_vlp16";
  sc.duration_s = 30.0;
  sc.seed = regressionSeed();
  const sim::Recording rec = sim::simulate(sc);
  const RunScore s = runPipeline(rec, setupConfig("spot_vlp16_vectornav", rec));
  printScore("legged 30 s", s);
  // Measured on the simulator's realistic defaults, the estimator given the shipped config and what a user
  // knows (the legged_vibrating IMU preset: 0.07 rad/s / 0.7 m/s^2 per sample at
  // rest), seed 1: ATE 5.0 mm, max 13.0 mm, final (unaligned) 161 mm over ~27 m; 2026 fused
  // points per scan. Thresholds within 2x.
  EXPECT_GE(s.scans, 298u);
  EXPECT_GT(s.points_fused, 1500u * s.scans);
  EXPECT_LT(s.ate_m, 0.01) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.026);
  EXPECT_LT(s.final_error_m, 0.2) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
