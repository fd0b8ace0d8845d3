// Drone: a Livox Avia (non-repetitive pattern, accelerometer in g) flying banked turns at 5 m/s
// with altitude changes over the simulated campus, run with the shipped config/livox_avia.yaml
// merged with the recording's parameters (setup_config.hpp).
#include <gtest/gtest.h>

#include "setup_config.hpp"
#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

TEST(RegressionDrone, AviaCampusThirtySecondsAccelInG) {
  sim::SimConfig sc;
  sc.scene = "campus";
  sc.trajectory = "drone";
  sc.lidar = "livox_avia";
  sc.accel_in_g = true;
  sc.duration_s = 30.0;
  sc.seed = regressionSeed();
  const sim::Recording rec = sim::simulate(sc);
  const RunScore s = runPipeline(rec, setupConfig("livox_avia", rec));
  printScore("drone 30 s", s);
  // Measured (seeds 1 / 2 / 3, PWLIO_REGRESSION_SEED): ATE 21.4 / 39.9 / 21.4 mm, max 36.5 / 59.9
  // / 39.8 mm, final (unaligned) 41 / 97 / 81 mm over ~130 m; 4730 fused points per scan (before
  // the speed defaults of docs/SPEED.md; with them, seed 1: ATE 15.5 mm, 3564 fused per scan).
  EXPECT_GE(s.scans, 298u);
  EXPECT_GT(s.points_fused, 2000u * s.scans);  // a collapse, not tuning
  EXPECT_LT(s.ate_m, 0.08) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.12);
  EXPECT_LT(s.final_error_m, 0.2) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
