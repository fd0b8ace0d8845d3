// Handheld walk with an Ouster OS1-64 (512 columns, 10 Hz) and a 200 Hz IMU in the simulated
// campus: accuracy and filter consistency with margin over the measured figures
// (docs/ESTIMATOR.md lists them).
#include <gtest/gtest.h>

#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

sim::Recording handheld(double duration_s) {
  sim::SimConfig sc;
  sc.scene = "campus";
  sc.trajectory = "handheld";
  sc.lidar = "ouster_os1_64";
  sc.lidar_columns = 512;
  sc.duration_s = duration_s;
  return sim::simulate(sc);
}

// Measured 1.8 mm ATE, 1.2 cm end-point drift over 20 s (4600 fused points per scan).
TEST(RegressionHandheld, Os1_64CampusTwentySecondsWithinTwoCentimetres) {
  const sim::Recording rec = handheld(20.0);
  const RunScore s = runPipeline(rec, configFor(rec));
  EXPECT_GE(s.scans, 195u);
  EXPECT_GT(s.points_fused, 1000u * s.scans);
  EXPECT_LT(s.ate_m, 0.02) << "ATE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.06);
  EXPECT_LT(s.final_error_m, 0.2);
  EXPECT_EQ(s.saturated_gyro, 0u);
}

// With the default point noise (0.2 m, which covers the map's correlated errors) the 6-dof
// pose NEES averaged over a 10 s run lies within the 5 %..95 % chi-square(6) quantiles
// [1.64, 12.59] (measured 4.1). With 0.02 m the filter is overconfident (NEES ~250).
TEST(RegressionHandheld, PoseNeesWithinChiSquareBounds) {
  const sim::Recording rec = handheld(10.0);
  const RunScore s = runPipeline(rec, configFor(rec));
  EXPECT_GT(s.mean_pose_nees, 1.64);
  EXPECT_LT(s.mean_pose_nees, 12.59);
  EXPECT_LT(s.ate_m, 0.02);
}

}  // namespace
}  // namespace pointwise_lio::regression
