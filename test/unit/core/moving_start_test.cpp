// Slow, steady moving start: a start at a constant ~0.7 m/s looks like rest to the IMU, so the
// pipeline checks every static-looking start against its first map matches and redoes it as a
// moving start when the map shows motion. A true static start stays static.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "pointwise_lio/core/pipeline.hpp"
#include "synthetic_world.hpp"

namespace pointwise_lio::core {
namespace {

PipelineConfig testConfig() { return test::syntheticWorldConfig(); }

struct StartResult {
  InitStatus status;
  double settled = 0.0;  ///< max position error relative to the pose 0.5 s after the start (m)
  double final_error = 0.0;
};

// Position relative to the first odometry, in its frame, against the same for the truth.
StartResult runStart(const test::SyntheticConfig& sc, const PipelineConfig& pc,
                     const std::vector<ImuSample>& imu) {
  const std::vector<Scan> scans = test::makeScans(sc);
  Pipeline pipeline(pc);
  std::vector<Odometry> odometry;
  std::size_t next_scan = 0;
  auto keep = [&](ProcessOutput&& out) {
    odometry.insert(odometry.end(), out.odometry.begin(), out.odometry.end());
  };
  for (const ImuSample& s : imu) {
    pipeline.addImu(s);
    while (next_scan < scans.size() && scans[next_scan].stamp + sc.scan_period_s <= s.t) {
      pipeline.addScan(scans[next_scan++]);
    }
    keep(pipeline.process());
  }
  keep(pipeline.flush());
  StartResult r;
  r.status = pipeline.initStatus();
  if (odometry.empty()) return {r.status, 1e9, 1e9};
  // Reference: the first odometry 0.5 s after the start (what the pipeline reported before a
  // replay of the start is not corrected afterwards, docs/ESTIMATOR.md).
  const double t_ref = odometry.front().t + 0.5;
  const Odometry& first = *std::find_if(odometry.begin(), odometry.end(),
                                        [t_ref](const Odometry& o) { return o.t >= t_ref; });
  const test::Pose gt0 = test::truePose(sc, first.t - sc.t0);
  const Eigen::Matrix3d R_est0 = first.q_world_imu.toRotationMatrix();
  for (const Odometry& o : odometry) {
    if (o.t < first.t) continue;
    const test::Pose gt = test::truePose(sc, o.t - sc.t0);
    const Eigen::Vector3d d_gt = gt0.R_world_imu.transpose() * (gt.p_world_imu - gt0.p_world_imu);
    const Eigen::Vector3d d_est = R_est0.transpose() * (o.p_world_imu - first.p_world_imu);
    r.final_error = (d_gt - d_est).norm();
    r.settled = std::max(r.settled, r.final_error);
  }
  return r;
}

StartResult runStart(const test::SyntheticConfig& sc, const PipelineConfig& pc) {
  return runStart(sc, pc, test::makeImu(sc));
}

// Moving at a steady 0.67 m/s from the first sample with a faint wobble: the IMU sees rest (a
// constant velocity has no specific force), only the map can tell.
test::SyntheticConfig slowStart(unsigned seed) {
  test::SyntheticConfig sc;
  sc.static_s = -2.0;      // already moving at the first sample
  sc.motion_scale = 0.05;
  sc.constant_velocity = Eigen::Vector3d(0.6, 0.3, 0.0);
  sc.duration_s = 6.0;
  sc.gyro_noise = 0.005;
  sc.accel_noise = 0.05;
  sc.seed = seed;
  return sc;
}

TEST(MovingStart, SlowSteadyStartIsDetectedFromTheMapAndConverges) {
  for (const unsigned seed : {7u, 3u}) {
    const StartResult r = runStart(slowStart(seed), testConfig());
    std::printf("[figures] slow moving start seed %u: %s; settled %.4f m, final %.4f m\n", seed,
                r.status.message.c_str(), r.settled, r.final_error);
    EXPECT_FALSE(r.status.static_start) << r.status.message;
    // Measured (seeds 7 / 3): settled 0.0115 / 0.0128 m, final 0.0055 / 0.0066 m.
    EXPECT_LT(r.settled, 0.026) << "seed " << seed;
    EXPECT_LT(r.final_error, 0.014) << "seed " << seed;
  }
}

TEST(MovingStart, WithoutTheMapCheckTheSlowStartPassesAsStaticAndDrifts) {
  PipelineConfig pc = testConfig();
  pc.init.bootstrap_max_replays = 0;  // no replay: the behaviour before the check
  const StartResult r = runStart(slowStart(7u), pc);
  std::printf("[figures] slow moving start, no map check: %s; final %.4f m\n",
              r.status.message.c_str(), r.final_error);
  // Measured (seed 7): final 0.121 m without the check, 0.0055 m with it.
  EXPECT_TRUE(r.status.static_start);
  EXPECT_GT(r.final_error, 0.06);
}

TEST(MovingStart, TrueStaticStartStaysStatic) {
  test::SyntheticConfig sc;
  sc.static_s = 1.0;
  sc.duration_s = 4.0;
  sc.gyro_noise = 0.005;
  sc.accel_noise = 0.05;
  const StartResult r = runStart(sc, testConfig());
  PipelineConfig no_check = testConfig();
  no_check.init.bootstrap_max_replays = 0;
  const StartResult unchecked = runStart(sc, no_check);
  std::printf("[figures] static start: %s; final %.4f m (without the check %.4f m)\n",
              r.status.message.c_str(), r.final_error, unchecked.final_error);
  EXPECT_TRUE(r.status.static_start) << r.status.message;
  EXPECT_EQ(r.final_error, unchecked.final_error);  // confirmed static: nothing replayed
  EXPECT_LT(r.final_error, 0.05);
}

// A constant accelerometer bias at a true static start: |f| = |g| + the bias along gravity. Left
// in the specific force (ba = 0), it was a vertical acceleration of the filter; on the simulated
// vehicle the static check integrated it into a spurious velocity and redid the start as a
// moving one, which tilted the world (docs/ESTIMATOR.md, accel bias at a static start). In this
// room the check holds, but the error still showed: final 0.051 m before the bias along gravity
// was estimated at initialisation, 0.030 m after (0.029 m without any bias).
TEST(MovingStart, StaticStartWithAccelBiasIsAsAccurateAsWithout) {
  test::SyntheticConfig sc;
  sc.static_s = 1.0;
  sc.duration_s = 4.0;
  sc.gyro_noise = 0.005;
  sc.accel_noise = 0.05;
  const Eigen::Vector3d ba_imu(0.02, -0.01, 0.1);  // m/s^2 (3x the simulator's 0.03 std)
  std::vector<ImuSample> imu = test::makeImu(sc);
  for (ImuSample& s : imu) s.accel_imu += ba_imu;
  const StartResult r = runStart(sc, testConfig(), imu);
  std::printf("[figures] static start, accel bias %.2f %.2f %.2f: %s; final %.4f m\n", ba_imu.x(),
              ba_imu.y(), ba_imu.z(), r.status.message.c_str(), r.final_error);
  EXPECT_TRUE(r.status.static_start) << r.status.message;
  EXPECT_LT(r.final_error, 0.04);
}

}  // namespace
}  // namespace pointwise_lio::core
