// Time anomalies fed to the Pipeline: IMU gaps, jitter and rate drops, the clock jumping back,
// scans far from the IMU stream, bad point times, input outpacing processing.
#include <gtest/gtest.h>

#include <random>

#include "pipeline_faults.hpp"

namespace pointwise_lio::core {
namespace {

using test::FaultRun;

// IMU only, as a node without a LiDAR feeds it: each sample `shift_s` earlier, process() after
// each (no flush).
FaultRun feedImuOnly(Pipeline& pipeline, const std::vector<ImuSample>& imu, double shift_s) {
  FaultRun run;
  for (ImuSample s : imu) {
    s.t -= shift_s;
    pipeline.addImu(s);
    run.append(pipeline.process());
  }
  return run;
}

// A 0.5 s IMU gap (below health/max_imu_gap = 1 s): propagated through on the LiDAR alone.
TEST(PipelineTimeFaults, ShortImuGapIsPropagatedThrough) {
  const test::SyntheticConfig sc = test::noisyWorld(6.0);
  const auto imu = test::withoutImu(test::makeImu(sc), sc, 3.0, 3.5);
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun run = test::feed(pipeline, imu, test::makeScans(sc), sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_EQ(pipeline.health().resets, 0u);
  EXPECT_EQ(pipeline.health().imu_gaps, 0u);
  EXPECT_LT(run.maxError(sc, 1.0, 6.0), 0.05);
}

// A 5 s IMU gap while at rest: beyond max_imu_gap the estimator resets cleanly (reason in the
// event), re-initialises from the samples after the gap (static start at the same place, so
// the new world frame equals the old) and tracks the motion that follows.
TEST(PipelineTimeFaults, LongImuGapResetsAndReinitialises) {
  test::SyntheticConfig sc = test::noisyWorld(10.0);
  sc.static_s = 7.0;
  const auto imu = test::withoutImu(test::makeImu(sc), sc, 1.5, 6.5);
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun run = test::feed(pipeline, imu, test::makeScans(sc), sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_EQ(pipeline.health().imu_gaps, 1u);
  EXPECT_EQ(run.count(HealthFault::kImuGap, HealthAction::kReset), 1u);
  EXPECT_TRUE(run.anyReasonContains("IMU gap of 5"));
  EXPECT_EQ(pipeline.initStatus().state, InitState::kInitialized);
  EXPECT_GT(run.lastTime(), sc.t0 + 9.9);
  EXPECT_LT(run.maxError(sc, 7.5, 10.0), 0.05);
  for (const Odometry& o : run.odometry) {  // nothing integrated inside the gap
    ASSERT_FALSE(o.t > sc.t0 + 1.5 + 1.0 && o.t < sc.t0 + 6.5);
  }
}

// Jitter: neighbouring samples swapped every 10th pair and every 25th sample repeated.
TEST(PipelineTimeFaults, ImuJitterAndDuplicatesAreHarmless) {
  const test::SyntheticConfig sc = test::noisyWorld(5.0);
  std::vector<ImuSample> imu;
  const std::vector<ImuSample> clean = test::makeImu(sc);
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (i % 20 == 10 && i + 1 < clean.size()) {
      imu.push_back(clean[i + 1]);
      imu.push_back(clean[i]);
      ++i;
      continue;
    }
    imu.push_back(clean[i]);
    if (i % 25 == 0) imu.push_back(clean[i]);
  }
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun run = test::feed(pipeline, imu, test::makeScans(sc), sc.scan_period_s);
  EXPECT_TRUE(run.all_finite);
  EXPECT_EQ(pipeline.health().resets + pipeline.health().divergences, 0u);
  EXPECT_LT(run.maxError(sc, 1.0, 5.0), 0.05);
  for (std::size_t i = 1; i < run.odometry.size(); ++i) {
    ASSERT_GE(run.odometry[i].t, run.odometry[i - 1].t);
  }
}

// The IMU rate drops from 200 Hz to 20 Hz for 2 s: reported (imu_rate_low) while it lasts,
// tracking continues, and the report clears when the rate is back.
TEST(PipelineTimeFaults, ImuRateDropIsReportedAndTracked) {
  const test::SyntheticConfig sc = test::noisyWorld(7.0);
  std::vector<ImuSample> imu;
  int i = 0;
  for (const ImuSample& s : test::makeImu(sc)) {
    const double t = s.t - sc.t0;
    if (t >= 3.0 && t < 5.0 && (i++ % 10) != 0) continue;
    imu.push_back(s);
  }
  Pipeline pipeline(test::faultTestConfig());
  bool low_seen = false, low_before = false;
  const FaultRun run = test::feed(pipeline, imu, test::makeScans(sc), sc.scan_period_s,
                                  [&](const ImuSample& s) {
                                    const double t = s.t - sc.t0;
                                    if (t > 4.0 && t < 5.0) low_seen |= pipeline.health().imu_rate_low;
                                    if (t > 1.5 && t < 3.0) low_before |= pipeline.health().imu_rate_low;
                                  });
  EXPECT_TRUE(run.all_finite);
  EXPECT_TRUE(low_seen);
  EXPECT_FALSE(low_before);
  EXPECT_FALSE(pipeline.health().imu_rate_low) << "rate back at 200 Hz";
  EXPECT_GT(pipeline.health().imu_rate_hz, 150.0);  // mean interval over ~0.5 s, settling
  EXPECT_LT(pipeline.health().imu_rate_hz, 201.0);
  EXPECT_EQ(pipeline.health().resets, 0u);
  EXPECT_LT(run.maxError(sc, 1.0, 7.0), 0.08);
}

// The recording played twice in a row (a looped bag: the clock jumps back 4 s): a clean reset
// with the reason, then the second pass tracks as well as the first.
TEST(PipelineTimeFaults, ClockJumpBackResetsCleanly) {
  const test::SyntheticConfig sc = test::noisyWorld(4.0);
  const std::vector<ImuSample> imu = test::makeImu(sc);
  const std::vector<Scan> scans = test::makeScans(sc);
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun first = test::feed(pipeline, imu, scans, sc.scan_period_s);
  const FaultRun second = test::feed(pipeline, imu, scans, sc.scan_period_s);
  test::printEvents(second, sc.t0);
  EXPECT_TRUE(first.all_finite && second.all_finite);
  EXPECT_EQ(pipeline.health().clock_jumps, 1u);
  EXPECT_EQ(second.count(HealthFault::kClockJumpBack, HealthAction::kReset), 1u);
  EXPECT_TRUE(second.anyReasonContains("jumped back by 4"));
  EXPECT_LT(second.maxError(sc, 1.0, 4.0), 0.05);
  EXPECT_GT(second.lastTime(), sc.t0 + 3.9);
  // A single stray old sample is dropped, not taken for a new clock.
  pipeline.addImu(imu.front());
  pipeline.process();
  EXPECT_EQ(pipeline.health().clock_jumps, 1u);
}

// IMU only, at rest (no LiDAR yet), the stamps jumping back 10 s: a reset with the reason, and
// the odometry resumes from the re-initialised static start, as before the jump.
TEST(PipelineTimeFaults, ClockJumpBackWithoutLidarResumesOdometry) {
  test::SyntheticConfig sc = test::noisyWorld(4.0);
  sc.static_s = 4.0;
  const std::vector<ImuSample> imu = test::makeImu(sc);
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun first = feedImuOnly(pipeline, imu, 0.0);
  const FaultRun second = feedImuOnly(pipeline, imu, 10.0);
  test::printEvents(second, sc.t0);
  EXPECT_GT(first.odometry.size(), 100u);
  EXPECT_EQ(second.count(HealthFault::kClockJumpBack, HealthAction::kReset), 1u);
  EXPECT_GT(second.odometry.size(), 100u) << "no odometry after the reset";
  EXPECT_TRUE(second.all_finite);
}

// The same jump as the node's input monitor sees it: it resets the pipeline itself (Pipeline::
// reset) before handing over the first sample 10 s back; the odometry resumes.
TEST(PipelineTimeFaults, ResetBeforeAnOlderImuStreamResumesOdometry) {
  test::SyntheticConfig sc = test::noisyWorld(4.0);
  sc.static_s = 4.0;
  const std::vector<ImuSample> imu = test::makeImu(sc);
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun before = feedImuOnly(pipeline, imu, 0.0);
  pipeline.reset();
  const FaultRun after = feedImuOnly(pipeline, imu, 10.0);
  EXPECT_GT(before.odometry.size(), 100u);
  EXPECT_GT(after.odometry.size(), 100u) << "no odometry after the reset";
}

// As test/ros/bad_input_check.cpp feeds the node: noise on the x gyro and the z accelerometer
// only (the other channels exactly zero), 4 s, a reset, then 5 s stamped 10 s earlier.
TEST(PipelineTimeFaults, ResetBeforeAnOlderImuStreamWithSilentAxesResumesOdometry) {
  Pipeline pipeline(test::faultTestConfig());
  auto stream = [&](double t0, double seconds) {
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.005);
    std::size_t odometry = 0;
    for (int i = 0; i < static_cast<int>(seconds * 200); ++i) {
      ImuSample s;
      s.t = t0 + i / 200.0;
      s.gyro_imu = Eigen::Vector3d(noise(rng), 0.0, 0.0);
      s.accel_imu = Eigen::Vector3d(0.0, 0.0, 9.81 + noise(rng));
      pipeline.addImu(s);
      odometry += pipeline.process().odometry.size();
    }
    return odometry;
  };
  EXPECT_GT(stream(1000.0, 4.0), 100u);
  pipeline.reset();
  EXPECT_GT(stream(994.0, 5.0), 100u) << "no odometry after the reset";
}

// A scan stamped 10 s ahead of the IMU stream: rejected with a reason, never buffered. A scan
// with relative point times (0..0.1 s, i.e. ~100 s in the past) is dropped as late points.
// The rest of the run is unaffected.
TEST(PipelineTimeFaults, ScansFarFromTheImuStreamAreRejected) {
  const test::SyntheticConfig sc = test::noisyWorld(5.0);
  std::vector<Scan> scans = test::makeScans(sc);
  for (TimedPoint& p : scans[25].points) p.t += 10.0;
  for (TimedPoint& p : scans[30].points) p.t -= scans[30].stamp;
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun run = test::feed(pipeline, test::makeImu(sc), scans, sc.scan_period_s);
  test::printEvents(run, sc.t0);
  EXPECT_TRUE(run.all_finite);
  EXPECT_EQ(pipeline.health().scans_rejected_time, 1u);
  EXPECT_EQ(run.count(HealthFault::kNone, HealthAction::kScanRejected), 1u);
  const auto relative = std::find_if(run.scans.begin(), run.scans.end(), [&](auto& r) {
    return r.stamp == scans[30].stamp;
  });
  ASSERT_NE(relative, run.scans.end());
  EXPECT_EQ(relative->points_used, 0u);
  EXPECT_GT(relative->points_late, 1000u);
  EXPECT_TRUE(run.anyReasonContains("from the IMU time"));
  EXPECT_EQ(pipeline.health().resets, 0u);
  EXPECT_LT(run.maxError(sc, 1.0, 5.0), 0.05);
}

// Unsorted, duplicated and (10 %) negative point times in every scan.
TEST(PipelineTimeFaults, UnsortedDuplicatedAndNegativePointTimes) {
  const test::SyntheticConfig sc = test::noisyWorld(5.0);
  std::vector<Scan> scans = test::makeScans(sc);
  std::mt19937 rng(5);
  std::size_t negative = 0;
  for (Scan& scan : scans) {
    const std::size_t n = scan.points.size();
    for (std::size_t i = 0; i < n; i += 7) scan.points.push_back(scan.points[i]);
    for (std::size_t i = 3; i < n; i += 10, ++negative) scan.points[i].t = -scan.points[i].t;
    std::shuffle(scan.points.begin(), scan.points.end(), rng);
  }
  Pipeline pipeline(test::faultTestConfig());
  const FaultRun run = test::feed(pipeline, test::makeImu(sc), scans, sc.scan_period_s);
  EXPECT_TRUE(run.all_finite);
  EXPECT_GT(pipeline.inputCounters().points_dropped_time, 0u);
  EXPECT_EQ(pipeline.health().resets + pipeline.health().divergences, 0u);
  EXPECT_LT(run.maxError(sc, 1.0, 5.0), 0.05);
}

// Input outpacing processing: 200 scans with no IMU, then 6000 IMU samples without a
// process() call. Both buffers stay bounded, the drops are counted.
TEST(PipelineTimeFaults, BuffersStayBounded) {
  test::SyntheticConfig sc = test::noisyWorld(30.0);
  sc.columns = 64;
  PipelineConfig pc = test::faultTestConfig();
  Pipeline pipeline(pc);
  const std::vector<Scan> scans = test::makeScans(sc);
  for (std::size_t i = 0; i < 200; ++i) pipeline.addScan(scans[i]);
  EXPECT_EQ(pipeline.health().scans_dropped_overflow,
            200u - static_cast<std::size_t>(pc.health.max_queued_scans));
  const std::vector<ImuSample> imu = test::makeImu(sc);
  for (std::size_t i = 0; i < 6000; ++i) pipeline.addImu(imu[i]);
  EXPECT_EQ(pipeline.health().imu_dropped_overflow,
            6000u - static_cast<std::size_t>(pc.health.max_queued_imu));
  const ProcessOutput out = pipeline.flush();
  EXPECT_FALSE(out.odometry.empty());
  EXPECT_EQ(pipeline.initStatus().state, InitState::kInitialized);
}

}  // namespace
}  // namespace pointwise_lio::core
