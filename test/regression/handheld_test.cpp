// Handheld walk with an Ouster OS1-64 (512 columns, 10 Hz) and a 200 Hz IMU in the simulated
// campus: accuracy and filter consistency with margin over the measured figures
// (docs/ESTIMATOR.md lists them).
#include <gtest/gtest.h>

#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

sim::Recording handheld(double duration_s, bool ideal = false) {
  sim::SimConfig sc;
  if (ideal) sim::setIdeal(sc);
  sc.scene = "campus";
  sc.trajectory = "handheld";
  sc.lidar = "ouster_os1_64";
  sc.lidar_columns = 512;
  sc.duration_s = duration_s;
  return sim::simulate(sc);
}

// Measured on the simulator's realistic defaults (handheld IMU, beam and range calibration
// errors, nominal extrinsic 0.5 deg / 1 cm off, LiDAR 3 ms late), seed 1: ATE 12.2 mm, max
// 24.7 mm, end-point 187 mm over 20 s (4157 fused points per scan). Thresholds within 2x.
TEST(RegressionHandheld, Os1_64CampusTwentySecondsWithinTwoCentimetres) {
  const sim::Recording rec = handheld(20.0);
  const RunScore s = runPipeline(rec, configFor(rec));
  printScore("handheld 20 s", s);
  EXPECT_GE(s.scans, 195u);
  EXPECT_GT(s.points_fused, 1000u * s.scans);
  EXPECT_LT(s.ate_m, 0.024) << "ATE after SE(3) alignment";
  EXPECT_LT(s.max_error_m, 0.049);
  EXPECT_LT(s.final_error_m, 0.37);
  EXPECT_EQ(s.saturated_gyro, 0u);
}

// Consistency of the covariance. On the ideal recording (sim::setIdeal: a quiet IMU, no LiDAR
// calibration errors, the nominal extrinsic exact, no clock offset: everything the filter
// models, the IMU noise still learned online) the 6-dof pose NEES averaged over a 10 s run lies
// within the 5 %..95 % chi-square(6) quantiles [1.64, 12.59]: measured 3.25 (ATE 2.0 mm). On the
// realistic recording (per-beam angle errors, range scale / offset, the extrinsic 0.5 deg / 1 cm
// off, the LiDAR 3 ms late: systematic, correlated over scans, not modelled) the filter is
// overconfident: measured 120 (ATE 5.9 mm); held within 2x so that it does not get worse.
TEST(RegressionHandheld, PoseNeesWithinChiSquareBoundsOnTheIdealRecording) {
  const sim::Recording rec = handheld(10.0, true);
  const RunScore s = runPipeline(rec, configFor(rec));
  printScore("handheld 10 s, ideal recording", s);
  EXPECT_GT(s.mean_pose_nees, 1.64);
  EXPECT_LT(s.mean_pose_nees, 12.59);
  EXPECT_LT(s.ate_m, 0.004);
}

TEST(RegressionHandheld, PoseNeesWithCalibrationErrorsDoesNotGrow) {
  const sim::Recording rec = handheld(10.0);
  const RunScore s = runPipeline(rec, configFor(rec));
  printScore("handheld 10 s, realistic recording", s);
  EXPECT_LT(s.mean_pose_nees, 240.0);
}

}  // namespace
}  // namespace pointwise_lio::regression
