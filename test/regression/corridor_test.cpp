// Corridor: a handheld VLP-16 in the simulated 120 m corridor, whose walls constrain everything
// but the motion along its axis (the degenerate direction), run with the shipped
// config/velodyne_vlp16.yaml merged with the recording's parameters (setup_config.hpp). Few
// points fuse (~770 per scan); the error grows along the axis, so the bounds are looser.
#include <gtest/gtest.h>

#include "setup_config.hpp"
#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

TEST(RegressionCorridor, Vlp16FortySecondsAlongTheDegenerateAxis) {
  sim::SimConfig sc;
  sc.scene = "corridor";
  sc.trajectory = "handheld";
  sc.lidar = "velodyne_vlp16";
  sc.duration_s = 40.0;
  sc.seed = regressionSeed();
  const sim::Recording rec = sim::simulate(sc);
  const RunScore s = runPipeline(rec, setupConfig("velodyne_vlp16", rec));
  printScore("corridor 40 s", s);
  // Measured on the simulator's realistic defaults, the estimator given the shipped config and what a user
  // knows, seed 1: ATE 16.9 mm, max 33.5 mm, final (unaligned) 358 mm over ~47 m;
  // 526 fused points per scan. Thresholds within 2x.
  EXPECT_GE(s.scans, 398u);
  EXPECT_GT(s.points_fused, 500u * s.scans);
  EXPECT_LT(s.ate_m, 0.033) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.065);
  EXPECT_LT(s.final_error_m, 0.45) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
