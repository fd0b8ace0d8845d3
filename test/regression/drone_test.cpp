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
  // Measured on the simulator's realistic defaults (drone IMU with rotor vibration, beam and
  // range calibration errors, nominal extrinsic 0.5 deg / 1 cm off, LiDAR 3 ms late; the
  // estimator gets the shipped config and what a user knows), seed 1: ATE 33.4 mm, max 67 mm,
  // final (unaligned) 0.62 m over ~130 m; 3117 fused points per scan (with the 0.5 m map voxel
  // of before: 61.3 / 143 mm, 0.80 m). Thresholds within 2x.
  // Most of the error is the Avia's beam calibration (docs/ESTIMATOR.md, ablations).
  EXPECT_GE(s.scans, 298u);
  EXPECT_GT(s.points_fused, 2000u * s.scans);  // a collapse, not tuning
  EXPECT_LT(s.ate_m, 0.065) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.13);
  EXPECT_LT(s.final_error_m, 1.2) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
