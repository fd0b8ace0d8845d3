// Vehicle: 759 m in 180 s through the simulated park with a Velodyne VLP-16 (the loop-drift
// benchmark's run, config/velodyne_vlp16.yaml), static start with the simulator's drawn
// accelerometer bias. The bias along gravity used to stay in the initial specific force, the
// static check then saw motion and redid the start as a moving one with free gravity, and the
// world ended tilted by 0.6-0.9 deg: the end-point error grew with the distance (vertical,
// 1.6 / 3.2 m for seeds 1 / 2; docs/ESTIMATOR.md, accel bias at a static start).
#include <gtest/gtest.h>

#include <cmath>

#include "pointwise_lio/core/so3.hpp"
#include "setup_config.hpp"
#include "stream_run.hpp"

namespace pointwise_lio::regression {
namespace {

/// Roll/pitch error (deg) of the last odometry in the start's yaw-aligned ground-truth frame.
double finalTiltDeg(const sim::Recording& rec, const std::vector<core::Odometry>& odometry) {
  const sim::GroundTruthPose g0 = groundTruthAt(rec.ground_truth, odometry.front().t);
  const Eigen::Matrix3d R0 = g0.q_world_imu.toRotationMatrix();
  const Eigen::Matrix3d R_yaw =
      Eigen::AngleAxisd(-std::atan2(R0(1, 0), R0(0, 0)), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  const core::Odometry& last = odometry.back();
  const sim::GroundTruthPose g = groundTruthAt(rec.ground_truth, last.t);
  const Eigen::Matrix3d R_gt = R_yaw * g.q_world_imu.toRotationMatrix();
  const Eigen::Vector3d e = core::so3::Log(R_gt * last.q_world_imu.toRotationMatrix().transpose());
  return e.head<2>().norm() * 180.0 / M_PI;
}

TEST(RegressionVehicle, Vlp16ParkLongLoopStaysLevelWithAccelBias) {
  sim::SimConfig sc;
  sc.scene = "park";
  sc.trajectory = "long_loop";
  sc.lidar = "velodyne_vlp16";
  sc.duration_s = 180.0;
  sc.seed = regressionSeed();
  const StreamedRun run = runPipelineStreamed(
      sc, [](const sim::Recording& rec) { return setupConfig("velodyne_vlp16", rec); });
  ASSERT_FALSE(run.odometry.empty());
  const double tilt_deg = finalTiltDeg(run.recording, run.odometry);
  printScore("vehicle park long_loop 180 s", run.score);
  std::printf("[figures] vehicle tilt at the end %.3f deg, accel bias %+.4f %+.4f %+.4f m/s^2\n",
              tilt_deg, run.recording.accel_bias_initial.x(), run.recording.accel_bias_initial.y(),
              run.recording.accel_bias_initial.z());
  // Measured on the simulator's realistic defaults, the estimator given the shipped config and what a user
  // knows, seed 1: end-point 0.84 m, tilt at the end 0.30 deg, ATE 0.137 m. (On the
  // old quiet simulator, seeds 1 / 2 / 3: end-point 0.22 / 0.70 / 0.29 m, tilt 0.10 / 0.51 /
  // 0.15 deg; seed 2's tilt is the horizontal accel bias at the start, not observable at rest.)
  EXPECT_LT(run.score.final_error_m, 1.6) << "unaligned end-point error after 759 m";
  EXPECT_LT(tilt_deg, 0.55) << "roll/pitch of the odometry frame";
  EXPECT_GT(run.score.points_fused, 2000u * run.score.scans);  // a collapse, not tuning
}

}  // namespace
}  // namespace pointwise_lio::regression
