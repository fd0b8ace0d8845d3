// Divergence faults fed to the Pipeline: each test injects one, asserts the reaction reported in
// the health events and report, that no odometry is ever NaN, and that tracking recovers.
#include <gtest/gtest.h>

#include <limits>

#include "pipeline_faults.hpp"

namespace pointwise_lio::core {
namespace {

using test::FaultRun;

// Accelerometer readings of 1e308 m/s^2 (finite; range and plausibility checks off) for 10 ms
// overflow the state to Inf/NaN: the last good state is restored and odometry stays finite.
TEST(PipelineFaults, StateOverflowRestoresLastGoodState) {
  const test::SyntheticConfig sc = test::noisyWorld(6.0);
  PipelineConfig pc = test::faultTestConfig();
  pc.imu.accel_range_m_s2 = 0.0;
  pc.health.max_imu_accel_m_s2 = 0.0;
  std::vector<ImuSample> imu = test::makeImu(sc);
  for (ImuSample& s : imu) {
    if (s.t - sc.t0 >= 3.0 && s.t - sc.t0 < 3.01) s.accel_imu.x() = 1e308;
  }
  Pipeline pipeline(pc);
  const FaultRun run = test::feed(pipeline, imu, test::makeScans(sc), sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_GE(run.count(HealthFault::kStateNotFinite, HealthAction::kRestored), 1u);
  EXPECT_EQ(pipeline.health().resets, 0u);
  EXPECT_GE(pipeline.health().restores, 1u);
  EXPECT_GT(run.lastTime(), sc.t0 + 5.9) << "odometry resumes";
  EXPECT_LT(run.maxError(sc, 4.0, 6.0), 0.1) << "close to the truth after the restore";
}

// The same values with the default plausibility check: dropped at the input, no divergence.
TEST(PipelineFaults, AbsurdImuValuesAreDroppedAsInvalid) {
  const test::SyntheticConfig sc = test::noisyWorld(5.0);
  std::vector<ImuSample> imu = test::makeImu(sc);
  for (ImuSample& s : imu) {
    if (s.t - sc.t0 >= 3.0 && s.t - sc.t0 < 3.05) s.gyro_imu.z() = 1e6;
  }
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun run = test::feed(pipeline, imu, test::makeScans(sc), sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  const auto absurd = static_cast<std::size_t>(std::count_if(
      imu.begin(), imu.end(), [](const ImuSample& s) { return s.gyro_imu.z() > 1e5; }));
  EXPECT_GE(absurd, 10u);
  EXPECT_EQ(pipeline.health().imu_dropped_absurd, absurd);
  EXPECT_EQ(pipeline.inputCounters().imu_dropped_invalid, absurd);
  EXPECT_EQ(pipeline.health().divergences, 0u);
  EXPECT_LT(run.maxError(sc, 1.0, 5.0), 0.05);
}

// A wrong accelerometer (+60 m/s^2 on x for 0.4 s, below its range) pushes the speed past
// health/max_speed (5 m/s here, the truth stays below 1.5 m/s): restored, then tracking again.
TEST(PipelineFaults, VelocityBeyondBoundRestores) {
  const test::SyntheticConfig sc = test::noisyWorld(7.0);
  PipelineConfig pc = test::faultTestConfig();
  pc.health.max_speed_m_s = 5.0;
  std::vector<ImuSample> imu = test::makeImu(sc);
  for (ImuSample& s : imu) {
    if (s.t - sc.t0 >= 3.0 && s.t - sc.t0 < 3.4) s.accel_imu.x() += 60.0;
  }
  const std::vector<Scan> scans = test::makeScans(sc);
  Pipeline pipeline(pc);
  const FaultRun run = test::feed(pipeline, imu, scans, sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_GE(run.count(HealthFault::kVelocityBound, HealthAction::kRestored), 1u);
  EXPECT_TRUE(run.anyReasonContains("m/s > 5"));
  EXPECT_GT(run.lastTime(), sc.t0 + 6.9);
  // The fault's tail after the last restore (< 0.1 s, up to ~5 m/s) is below every bound and
  // takes the LiDAR a few seconds to work off; without the check it is far worse.
  pc.health.divergence_check = false;
  Pipeline unchecked(pc);
  const FaultRun off = test::feed(unchecked, imu, scans, sc.scan_period_s);
  printf("max error 4-7 s: %.3f m with the check, %.3f m without\n", run.maxError(sc, 4, 7),
         off.maxError(sc, 4, 7));
  EXPECT_LT(run.maxError(sc, 6.5, 7.0), 0.3);
  EXPECT_LT(run.maxError(sc, 4.0, 7.0), 0.5 * off.maxError(sc, 4.0, 7.0));
  for (const Odometry& o : run.odometry) ASSERT_LT(o.v_world.norm(), 5.0 + 1e-9);
}

// Scans turned by 20 degrees about z for 0.5 s (a driver delivering misregistered clouds):
// the residuals explode (median |residual| > 0.25 m); those scans are not mapped and the
// state before them is restored.
TEST(PipelineFaults, ExplodingResidualsRestoreAndKeepTheMapClean) {
  const test::SyntheticConfig sc = test::noisyWorld(7.0);
  std::vector<Scan> scans = test::makeScans(sc);
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(0.35f, Eigen::Vector3f::UnitZ()).matrix();
  for (Scan& scan : scans) {
    if (scan.stamp - sc.t0 < 3.0 || scan.stamp - sc.t0 >= 3.5) continue;
    for (TimedPoint& p : scan.points) p.p_lidar = turn * p.p_lidar;
  }
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun run = test::feed(pipeline, test::makeImu(sc), scans, sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_GE(run.count(HealthFault::kResidualsExploded, HealthAction::kRestored), 1u);
  std::size_t flagged = 0;
  for (const ScanReport& r : run.scans) flagged += r.fault != HealthFault::kNone;
  EXPECT_GE(flagged, 5u);
  EXPECT_LT(run.maxError(sc, 5.0, 7.0), 0.1) << "tracking after the fault";
}

// LiDAR points scrambled (random, in a 16 m cube) for 1 s: few points match a plane, the
// fused share collapses; after health/collapse_scans scans in a row the last good state is
// restored. The residual check, which fires first on this fault, is off here to test this
// one, and the collapse share is raised to 30 % (random points next to a wall still match).
TEST(PipelineFaults, CollapsedMatchesAreDetected) {
  const test::SyntheticConfig sc = test::noisyWorld(7.0);
  std::vector<Scan> scans = test::makeScans(sc);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-8.0f, 8.0f);
  for (Scan& scan : scans) {
    if (scan.stamp - sc.t0 < 3.0 || scan.stamp - sc.t0 >= 4.0) continue;
    for (TimedPoint& p : scan.points) p.p_lidar = Eigen::Vector3f(u(rng), u(rng), u(rng));
  }
  PipelineConfig pc = test::faultTestConfig();
  pc.health.max_median_residual_m = 1e3;
  pc.health.collapse_fused_fraction = 0.3;
  Pipeline pipeline(pc);
  const FaultRun run = test::feed(pipeline, test::makeImu(sc), scans, sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_GE(run.count(HealthFault::kPointsCollapsed, HealthAction::kRestored), 1u);
  EXPECT_TRUE(run.anyReasonContains("scans in a row"));
  EXPECT_LT(run.maxError(sc, 5.0, 7.0), 0.1);
}

// A fault that does not go away (the state overflows on every sample for 1 s while at rest):
// restored max_restores times, then a clean reset; after the fault it re-initialises (static
// start at the origin again) and tracks the motion that follows.
TEST(PipelineFaults, RepeatedDivergenceResetsCleanly) {
  test::SyntheticConfig sc = test::noisyWorld(8.0);
  sc.static_s = 4.5;
  PipelineConfig pc = test::faultTestConfig();
  pc.imu.accel_range_m_s2 = 0.0;
  pc.health.max_imu_accel_m_s2 = 0.0;
  std::vector<ImuSample> imu = test::makeImu(sc);
  for (ImuSample& s : imu) {
    if (s.t - sc.t0 >= 2.0 && s.t - sc.t0 < 3.0) s.accel_imu.z() = 1e308;
  }
  Pipeline pipeline(pc);
  const FaultRun run = test::feed(pipeline, imu, test::makeScans(sc), sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_GE(pipeline.health().resets, 1u);
  EXPECT_GE(pipeline.health().restores, static_cast<std::size_t>(pc.health.max_restores));
  EXPECT_GE(run.count(HealthFault::kStateNotFinite, HealthAction::kReset), 1u);
  EXPECT_EQ(pipeline.initStatus().state, InitState::kInitialized);
  EXPECT_GT(run.lastTime(), sc.t0 + 7.9);
  EXPECT_LT(run.maxError(sc, 4.0, 8.0), 0.1) << "after re-initialisation";
}

}  // namespace
}  // namespace pointwise_lio::core
