// Handheld Livox Mid-360 (360 deg non-repetitive pattern, accelerometer in g) walking the
// simulated warehouse, run with the shipped config/livox_mid360.yaml
// merged with the recording's parameters (setup_config.hpp).
#include <gtest/gtest.h>

#include "setup_config.hpp"
#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

TEST(RegressionMid360, HandheldWarehouseThirtySecondsAccelInG) {
  sim::SimConfig sc;
  sc.scene = "warehouse";
  sc.trajectory = "handheld";
  sc.lidar = "livox_mid360";
  sc.accel_in_g = true;
  sc.duration_s = 30.0;
  sc.seed = regressionSeed();
  const sim::Recording rec = sim::simulate(sc);
  const RunScore s = runPipeline(rec, setupConfig("livox_mid360", rec));
  printScore("mid360 30 s", s);
  // Measured (seeds 1 / 2 / 3, PWLIO_REGRESSION_SEED): ATE 2.6 / 8.0 / 2.2 mm, max 6.2 / 15.4 /
  // 4.6 mm, final (unaligned) 12 / 88 / 19 mm over ~35 m; 4130 fused points per scan (before
  // the speed defaults of docs/SPEED.md; with them, seed 1: ATE 3.1 mm, 3116 fused per scan).
  EXPECT_GE(s.scans, 298u);
  EXPECT_GT(s.points_fused, 2000u * s.scans);  // a collapse, not tuning
  EXPECT_LT(s.ate_m, 0.02) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.04);
  EXPECT_LT(s.final_error_m, 0.2) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
