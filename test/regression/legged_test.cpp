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
  // Measured with the VLP-16 tuning of d058d83 (knn 12, map voxel 0.25 m, 2800 points per scan),
  // seeds 1 / 2 / 3 (PWLIO_REGRESSION_SEED): ATE 2.6 / 4.7 / 3.4 mm, max 8.5 / 11.5 / 9.0 mm, final
  // (unaligned) 40 / 89 / 33 mm over ~27 m; 2300 fused points per scan. (Before it: ATE 5.4-7.0
  // mm, final 28-146 mm.) With init/static_gravity_std 0.05 (e5f30f6): ATE 2.0 / 1.8 / 2.3 mm.
  EXPECT_GE(s.scans, 298u);
  EXPECT_GT(s.points_fused, 1500u * s.scans);
  EXPECT_LT(s.ate_m, 0.012) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.03);
  EXPECT_LT(s.final_error_m, 0.2) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
