// A Spot-like robot that stands, then trots off (issue 17): VLP-16 in the campus, 2 s at rest,
// then the legged gait ramping up to 1 m/s, with a quiet and with a vibrating IMU at 100, 200
// and 400 Hz, three seeds each, with the shipped config/spot_vlp16_vectornav.yaml. Before the
// fix, the first scans at rest did not match (16 rings: neighbours on one ring), the map check
// of the static start ran only once the robot walked, read the IMU-only twin's drift as a
// velocity error and replayed the start as a moving one: the published odometry jumped 0.47 m
// (seed 1) and 1.35 m (seed 2) at 3.3 s and kept the offset (ATE 0.18 / 0.41 m).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "setup_config.hpp"
#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

struct StartFigures {
  core::InitStatus init;
  double max_step_excess_m = 0.0;  ///< largest |step| of the odometry minus the truth's step
  double first_10m_error_m = 0.0;  ///< displacement error from the first pose to 10 m of path
  double first_pose_s = 0.0;       ///< first published pose, s after the recording start
  RunScore score;
};

// Truth displacement in the estimator's frame (gravity-aligned, yaw of the first pose zero).
Eigen::Vector3d truthDisplacement(const sim::Recording& rec, double t0, double t1) {
  const sim::GroundTruthPose g0 = groundTruthAt(rec.ground_truth, t0);
  const Eigen::Matrix3d R0 = g0.q_world_imu.toRotationMatrix();
  const Eigen::Matrix3d Ryaw =
      Eigen::AngleAxisd(-std::atan2(R0(1, 0), R0(0, 0)), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  return Ryaw * (groundTruthAt(rec.ground_truth, t1).p_world_imu - g0.p_world_imu);
}

StartFigures runStart(const sim::SimConfig& sc) {
  const sim::Recording rec = sim::simulate(sc);
  core::Pipeline pipeline(setupConfig("spot_vlp16_vectornav", rec));
  std::vector<core::Odometry> odometry;
  feedRecording(rec, pipeline, [&](core::ProcessOutput&& out) {
    odometry.insert(odometry.end(), out.odometry.begin(), out.odometry.end());
  });
  StartFigures f;
  f.init = pipeline.initStatus();
  if (odometry.size() < 2) return f;
  f.first_pose_s = odometry.front().t - rec.ground_truth.front().t;
  double path = 0.0;
  bool at_10m = false;
  for (std::size_t i = 1; i < odometry.size(); ++i) {
    const double t0 = odometry[i - 1].t, t1 = odometry[i].t;
    const double truth_step = truthDisplacement(rec, t0, t1).norm();
    const double step = (odometry[i].p_world_imu - odometry[i - 1].p_world_imu).norm();
    f.max_step_excess_m = std::max(f.max_step_excess_m, step - truth_step);
    path += truth_step;
    if (!at_10m && path >= 10.0) {
      at_10m = true;
      const Eigen::Vector3d d_est = odometry[i].p_world_imu - odometry.front().p_world_imu;
      f.first_10m_error_m = (d_est - truthDisplacement(rec, odometry.front().t, t1)).norm();
    }
  }
  if (!at_10m) f.first_10m_error_m = 1e9;
  scoreTrajectory(rec.ground_truth, odometry, f.score);
  return f;
}

// The simulator's realistic defaults (field imperfections, nominal extrinsic 0.5 deg / 1 cm off,
// LiDAR 3 ms late, movers) with the legged IMU presets: "legged" (0.018 rad/s / 0.18 m/s^2 per
// sample at rest, 200 Hz) and "legged_vibrating" (0.069 / 0.70 at rest, 0.095 / 0.95 trotting).
sim::SimConfig standThenTrot(double rate_hz, bool vibrating, std::uint64_t seed) {
  sim::SimConfig sc;
  sc.scene = "campus";
  sc.trajectory = "legged";
  sc.lidar = "velodyne_vlp16";
  sc.duration_s = 14.0;
  sc.static_start_s = 2.0;
  sc.imu_rate_hz = rate_hz;
  sc.imu_preset = vibrating ? "legged_vibrating" : "legged";
  sc.seed = seed;
  return sc;
}

TEST(RegressionLeggedStart, StandThenTrotNeitherJumpsNorIsRedone) {
  double worst_step = 0.0, worst_10m = 0.0, worst_ate = 0.0;
  for (double rate : {100.0, 200.0, 400.0}) {
    for (bool vibrating : {false, true}) {
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        const StartFigures f = runStart(standThenTrot(rate, vibrating, seed));
        std::printf("[figures] stand-then-trot %3.0f Hz %s seed %llu: %s; first pose %.2f s, "
                    "max step excess %.4f m, first-10-m error %.4f m, ATE %.4f m\n",
                    rate, vibrating ? "vibrating" : "quiet    ",
                    static_cast<unsigned long long>(seed), f.init.message.c_str(),
                    f.first_pose_s, f.max_step_excess_m, f.first_10m_error_m, f.score.ate_m);
        const std::string what = std::to_string(static_cast<int>(rate)) + " Hz " +
                                 (vibrating ? "vibrating" : "quiet") + " seed " +
                                 std::to_string(seed);
        EXPECT_TRUE(f.init.static_start) << what << ": " << f.init.message;
        EXPECT_LT(f.first_pose_s, 1.0) << what << ": odometry withheld too long";
        // Measured: up to 12.6 mm at 100 Hz (a scan's correction between two IMU samples 1 cm
        // of trot apart), 7.5 mm at 200 Hz, 3.4 mm at 400 Hz; before the fix: 0.47 / 1.35 m.
        EXPECT_LT(f.max_step_excess_m, rate < 150.0 ? 0.025 : 0.015) << what;
        worst_step = std::max(worst_step, f.max_step_excess_m);
        worst_10m = std::max(worst_10m, f.first_10m_error_m);
        worst_ate = std::max(worst_ate, f.score.ate_m);
      }
    }
  }
  std::printf("[figures] stand-then-trot worst: step excess %.4f m, first-10-m %.4f m, ATE %.4f m\n",
              worst_step, worst_10m, worst_ate);
  // Measured worst of the 18 runs: first-10-m 0.171 m (the start's tilt from a biased
  // accelerometer and the 0.5 deg extrinsic error over 10 m), ATE 0.0268 m.
  EXPECT_LT(worst_10m, 0.34);
  EXPECT_LT(worst_ate, 0.05);
}

}  // namespace
}  // namespace pointwise_lio::regression
