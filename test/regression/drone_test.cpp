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
  // estimator gets the shipped config and what a user knows), seed 1: ATE 61.3 mm, max 143 mm,
  // final (unaligned) 0.80 m over ~130 m; 3364 fused points per scan. Thresholds within 2x.
  // Most of the error is the Avia's beam calibration (docs/ESTIMATOR.md, ablations).
  EXPECT_GE(s.scans, 298u);
  EXPECT_GT(s.points_fused, 2000u * s.scans);  // a collapse, not tuning
  EXPECT_LT(s.ate_m, 0.12) << "ATE RMSE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.28);
  EXPECT_LT(s.final_error_m, 1.6) << "unaligned end-point error";
}

}  // namespace
}  // namespace pointwise_lio::regression
