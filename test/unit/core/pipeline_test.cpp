// End-to-end Pipeline tests on the synthetic room: accuracy, arrival order, counters, reset.
#include "pointwise_lio/core/pipeline.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>

#include "pointwise_lio/core/so3.hpp"
#include "synthetic_world.hpp"

namespace pointwise_lio::core {
namespace {

PipelineConfig testConfig() { return test::syntheticWorldConfig(); }

struct RunResult {
  std::vector<Odometry> odometry;
  std::vector<ScanReport> scans;
  double max_position_error = 0.0;
  double max_rotation_error = 0.0;
};

void score(const test::SyntheticConfig& sc, RunResult& r) {
  for (const Odometry& o : r.odometry) {
    const test::Pose gt = test::truePose(sc, o.t - sc.t0);
    r.max_position_error = std::max(r.max_position_error, (o.p_world_imu - gt.p_world_imu).norm());
    const Eigen::Matrix3d dR = gt.R_world_imu.transpose() * o.q_world_imu.toRotationMatrix();
    r.max_rotation_error = std::max(r.max_rotation_error, so3::Log(dR).norm());
  }
}

void append(ProcessOutput&& from, RunResult& to) {
  to.odometry.insert(to.odometry.end(), from.odometry.begin(), from.odometry.end());
  to.scans.insert(to.scans.end(), from.scans.begin(), from.scans.end());
}

// Feeds data the way a driver delivers it: IMU as it comes, each scan after its last point.
RunResult runInOrder(const test::SyntheticConfig& sc, const PipelineConfig& pc) {
  const std::vector<ImuSample> imu = test::makeImu(sc);
  const std::vector<Scan> scans = test::makeScans(sc);
  Pipeline pipeline(pc);
  RunResult r;
  std::size_t next_scan = 0;
  for (const ImuSample& s : imu) {
    pipeline.addImu(s);
    while (next_scan < scans.size() && scans[next_scan].stamp + sc.scan_period_s <= s.t) {
      pipeline.addScan(scans[next_scan++]);
    }
    append(pipeline.process(), r);
  }
  append(pipeline.flush(), r);
  score(sc, r);
  return r;
}

TEST(Pipeline, TracksSmoothMotionInSyntheticRoom) {
  test::SyntheticConfig sc;
  sc.gyro_noise = 0.005;
  sc.accel_noise = 0.05;
  sc.range_noise = 0.01;
  const RunResult r = runInOrder(sc, testConfig());
  ASSERT_GE(r.scans.size(), 55u);
  EXPECT_LT(r.max_position_error, 0.05);
  EXPECT_LT(r.max_rotation_error, 0.01);
  std::size_t fused = 0;
  for (const ScanReport& s : r.scans) fused += s.points_fused;
  EXPECT_GT(fused, 50u * r.scans.size());
  // The reported covariance stays symmetric positive definite.
  const Eigen::Matrix<double, 6, 6> C = r.odometry.back().pose_covariance;
  EXPECT_LT((C - C.transpose()).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff());
  EXPECT_EQ(C.llt().info(), Eigen::Success);
  // Odometry at IMU rate, strictly increasing in time.
  EXPECT_GE(r.odometry.size(), 1100u);
  for (std::size_t i = 1; i < r.odometry.size(); ++i) {
    ASSERT_GE(r.odometry[i].t, r.odometry[i - 1].t);
  }
}

TEST(Pipeline, ArrivalOrderDoesNotMatter) {
  test::SyntheticConfig sc;
  sc.duration_s = 3.0;
  const PipelineConfig pc = testConfig();
  const RunResult ordered = runInOrder(sc, pc);
  // Scans first, IMU shuffled in blocks, then one flush.
  std::vector<ImuSample> imu = test::makeImu(sc);
  for (std::size_t i = 0; i + 4 < imu.size(); i += 5)
    std::reverse(imu.begin() + i, imu.begin() + i + 5);
  Pipeline pipeline(pc);
  for (const Scan& s : test::makeScans(sc)) pipeline.addScan(s);
  for (const ImuSample& s : imu) pipeline.addImu(s);
  RunResult shuffled;
  append(pipeline.flush(), shuffled);
  score(sc, shuffled);
  ASSERT_FALSE(shuffled.odometry.empty());
  EXPECT_EQ(pipeline.inputCounters().imu_dropped_out_of_order, 0u);
  EXPECT_LT((shuffled.odometry.back().p_world_imu - ordered.odometry.back().p_world_imu).norm(),
            1e-3);
  EXPECT_LT(shuffled.max_position_error, 0.05);
}

TEST(Pipeline, CountsInvalidAndLateInput) {
  test::SyntheticConfig sc;
  sc.duration_s = 2.0;
  Pipeline pipeline(testConfig());
  const std::vector<ImuSample> imu = test::makeImu(sc);
  for (const ImuSample& s : imu) pipeline.addImu(s);
  ImuSample bad = imu.back();
  bad.gyro_imu.x() = std::numeric_limits<double>::quiet_NaN();
  pipeline.addImu(bad);
  pipeline.flush();
  pipeline.addImu(imu.front());  // older than fused data
  Scan late = test::makeScans(sc).front();
  late.points[0].p_lidar.x() = std::numeric_limits<float>::quiet_NaN();
  pipeline.addScan(late);
  const ProcessOutput out = pipeline.process();
  const InputCounters& c = pipeline.inputCounters();
  EXPECT_EQ(c.imu_dropped_invalid, 1u);
  EXPECT_EQ(c.imu_dropped_out_of_order, 1u);
  EXPECT_EQ(c.points_dropped_invalid, 1u);
  EXPECT_GT(c.points_dropped_late, 100u);
  ASSERT_EQ(out.scans.size(), 1u);
  EXPECT_EQ(out.scans[0].points_fused, 0u);
  EXPECT_EQ(out.scans[0].points_used, 0u);
  EXPECT_EQ(out.scans[0].points_late, c.points_dropped_late);
}

// A start already moving at ~2 m/s: the initial velocity is unknown (guess 0) and the tilt of
// the first pose is only approximate. Before the moving-start bootstrap (replay with the
// velocity observed by the first map match) and the free gravity state, this ended 4.6 m off;
// with only the free gravity, 0.07 m in the last 2 s and 0.17 m just after the start.
struct MovingStartErrors {
  double settled = 0.0;  ///< max relative position error from 0.5 s after initialisation (m)
  double late = 0.0;     ///< same over the last 2 s (m)
};

MovingStartErrors runMovingStart(const test::SyntheticConfig& sc) {
  const RunResult r = runInOrder(sc, testConfig());
  MovingStartErrors e;
  if (r.odometry.size() < 500u) return {1e9, 1e9};
  // The world frame is the gravity-aligned first pose: compare motion relative to it.
  const Odometry& first = r.odometry.front();
  const test::Pose gt0 = test::truePose(sc, first.t - sc.t0);
  const Eigen::Matrix3d R_est0 = first.q_world_imu.toRotationMatrix();
  for (const Odometry& o : r.odometry) {
    if (o.t - first.t < 0.5) continue;  // the bootstrap's odometry is not corrected afterwards
    const test::Pose gt = test::truePose(sc, o.t - sc.t0);
    const Eigen::Vector3d d_gt = gt0.R_world_imu.transpose() * (gt.p_world_imu - gt0.p_world_imu);
    const Eigen::Vector3d d_est = R_est0.transpose() * (o.p_world_imu - first.p_world_imu);
    const double err = (d_gt - d_est).norm();
    e.settled = std::max(e.settled, err);
    if (o.t - sc.t0 >= sc.duration_s - 2.0) e.late = std::max(e.late, err);
  }
  return e;
}

TEST(Pipeline, MovingStartConverges) {
  test::SyntheticConfig sc;
  sc.static_s = -2.0;  // already moving at the first sample
  sc.motion_scale = 2.0;
  sc.duration_s = 6.0;
  sc.gyro_noise = 0.005;
  sc.accel_noise = 0.05;
  Pipeline pipeline(testConfig());
  for (const ImuSample& s : test::makeImu(sc)) pipeline.addImu(s);
  pipeline.flush();
  ASSERT_EQ(pipeline.initStatus().state, InitState::kInitialized);
  EXPECT_FALSE(pipeline.initStatus().static_start);
  const MovingStartErrors e = runMovingStart(sc);
  EXPECT_LT(e.settled, 0.05) << "relative position error from 0.5 s after initialisation";
  EXPECT_LT(e.late, 0.04) << "relative position error in the last 2 s";
}

// Faster (scale 3: tilt error of the start ~0.3 rad) and other noise seeds. Not covered: a
// slow moving start (scale 1) whose gyro std (0.029 rad/s) passes as static; it then starts
// with v = 0 (std 0.01 m/s) and gravity pinned and ends ~0.7 m off (docs/ESTIMATOR.md).
TEST(Pipeline, MovingStartConvergesFasterAndWithOtherSeeds) {
  for (const double scale : {3.0}) {
    for (const unsigned seed : {3u, 11u}) {
      test::SyntheticConfig sc;
      sc.static_s = -2.0;
      sc.motion_scale = scale;
      sc.duration_s = 6.0;
      sc.gyro_noise = 0.005;
      sc.accel_noise = 0.05;
      sc.seed = seed;
      const MovingStartErrors e = runMovingStart(sc);
      printf("moving start scale %.1f seed %u: settled %.4f m, last 2 s %.4f m\n", scale, seed,
             e.settled, e.late);
      EXPECT_LT(e.settled, 0.1) << "scale " << scale << " seed " << seed;
      EXPECT_LT(e.late, 0.08) << "scale " << scale << " seed " << seed;
    }
  }
}

TEST(Pipeline, OdometryEveryNPoints) {
  test::SyntheticConfig sc;
  sc.duration_s = 2.0;
  PipelineConfig pc = testConfig();
  pc.odometry_every_n_points = 100;
  const RunResult r = runInOrder(sc, pc);
  std::size_t fused = 0;
  for (const ScanReport& s : r.scans) fused += s.points_fused;
  const std::size_t imu_odometry = 2 * 200 - 100;  // after the 0.5 s initialisation window
  EXPECT_GT(r.odometry.size(), imu_odometry + fused / 100 - 20);
}

TEST(Pipeline, ResetClearsStateAndMap) {
  test::SyntheticConfig sc;
  sc.duration_s = 2.0;
  Pipeline pipeline(testConfig());
  for (const ImuSample& s : test::makeImu(sc)) pipeline.addImu(s);
  for (const Scan& s : test::makeScans(sc)) pipeline.addScan(s);
  pipeline.flush();
  EXPECT_GT(pipeline.mapSize(), 100u);
  EXPECT_EQ(pipeline.initStatus().state, InitState::kInitialized);
  pipeline.reset();
  EXPECT_EQ(pipeline.mapSize(), 0u);
  EXPECT_FALSE(pipeline.hasOdometry());
  EXPECT_EQ(pipeline.initStatus().state, InitState::kWaitingForImu);
}

}  // namespace
}  // namespace pointwise_lio::core
