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
  // Measured with the VLP-16 tuning of d058d83 (knn 12, map voxel 0.25 m, 2800 points per scan),
  // seeds 1 / 2 / 3 (PWLIO_REGRESSION_SEED): ATE 10.1 / 15.8 / 12.2 mm, max 50 / 85 / 54 mm, final
  // (unaligned) 236 / 249 / 77 mm over ~47 m; 765 fused points per scan. (Before it: ATE
  // 29.5-36.7 mm, max 129-152 mm.)
  EXPECT_GE(s.scans, 398u);
  EXPECT_GT(s.points_fused, 500u * s.scans);
  EXPECT_LT(s.ate_m, 0.035) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.2);
  EXPECT_LT(s.final_error_m, 0.45) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
