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
  // Measured on the simulator's realistic defaults, the estimator given the shipped config and what a user
  // knows, seed 1: ATE 6.9 mm, max 20.3 mm, final (unaligned) 208 mm over ~35 m;
  // 3074 fused points per scan. Thresholds within 2x.
  EXPECT_GE(s.scans, 298u);
  EXPECT_GT(s.points_fused, 2000u * s.scans);  // a collapse, not tuning
  EXPECT_LT(s.ate_m, 0.0135) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.04);
  EXPECT_LT(s.final_error_m, 0.4) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
