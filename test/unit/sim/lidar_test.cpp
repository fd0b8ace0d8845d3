// LiDAR simulation: every model's points lie on the scene's surfaces when put into the world
// with the exact pose at their own time; per-point times are monotonic within [0, period)
// of the scan start; the time offset and extrinsic are applied; point counts are realistic.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <cmath>

#include "pointwise_lio/sim/lidar_model.hpp"
#include "pointwise_lio/sim/scene.hpp"
#include "pointwise_lio/sim/simulator.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::sim {
namespace {

/// Exact returns with perfect calibration (ideal: no beam errors, movers or time offset).
SimConfig shortRecording(const std::string& lidar) {
  SimConfig c;
  setIdeal(c);
  c.lidar = lidar;
  c.scene = "warehouse";
  c.trajectory = "handheld";
  c.duration_s = 2.0;
  c.static_start_s = 0.5;
  c.noise_free = true;
  return c;
}

class EveryLidar : public ::testing::TestWithParam<std::string> {};

/// Largest |signed distance| of the recorded static-surface points put into the world with the
/// exact IMU pose (the body's, turned by the mount) at each point's own time and the TRUE
/// extrinsic (every 7th point of scans first, first + step, ...). `movers_off`: how many mover
/// points lie more than 5 cm from every static surface, of `movers` checked.
double worstSurfaceDistance(const SimConfig& c, size_t first_scan, size_t scan_step,
                            size_t* checked, size_t* movers = nullptr,
                            size_t* movers_off = nullptr) {
  const Recording rec = simulate(c);
  const Eigen::Quaterniond q_body_imu(rec.imu_truth.R_body_imu);
  const Scene scene = makeScene(c.scene);
  TrajectoryOptions options;
  options.duration_s = c.duration_s;
  options.static_start_s = c.static_start_s;
  const Trajectory traj = makeTrajectory(c.trajectory, scene.track(), options);
  double worst = 0.0;
  for (size_t k = first_scan; k < rec.scans.size(); k += scan_step) {
    const core::Scan& scan = rec.scans[k];
    for (size_t i = 0; i < scan.points.size(); i += 7) {
      const core::TimedPoint& pt = scan.points[i];
      const double t_imu = pt.t - c.lidar_time_offset_s - c.start_time_s;  // trajectory time
      Eigen::Quaterniond q_world_body;
      Eigen::Vector3d p_world_imu;
      traj.pose(t_imu, q_world_body, p_world_imu);
      const Eigen::Quaterniond q_world_imu = q_world_body * q_body_imu;
      const Eigen::Vector3d p_imu = rec.q_imu_lidar * pt.p_lidar.cast<double>() + rec.p_imu_lidar;
      const double d = std::abs(scene.signedDistance(q_world_imu * p_imu + p_world_imu));
      if (rec.channels[k].source[i] == PointSource::kMover) {
        if (movers) ++*movers;
        if (movers_off) *movers_off += d > 0.05;
        continue;
      }
      worst = std::max(worst, d);
      ++*checked;
    }
  }
  return worst;
}

TEST_P(EveryLidar, PointsLieOnSurfacesAtTheirOwnTimes) {
  SimConfig c = shortRecording(GetParam());
  c.lidar_time_offset_s = 0.013;
  size_t checked = 0;
  const double worst = worstSurfaceDistance(c, 0, 5, &checked);
  EXPECT_GT(checked, 1000u);
  // float32 coordinates (~1e-5 m at 100 m) and the 50 us pose table (<1e-6 m).
  EXPECT_LT(worst, 2e-4) << GetParam();
}

TEST(Lidar, PointsLieOnSurfacesDuringA60RadPerSecondSpin) {
  SimConfig c = shortRecording("velodyne_vlp16");
  c.trajectory = "aggressive";
  c.duration_s = 4.3;  // the first spin (yaw, 62.8 rad/s peak) runs from t = 3.5 s to 4.5 s
  size_t checked = 0;
  const double worst = worstSurfaceDistance(c, 35, 1, &checked);
  EXPECT_GT(checked, 10000u);
  EXPECT_LT(worst, 2e-4);
}

// The realistic defaults, measured exactly (noise_free): the IMU mounted upside down and
// yawed 90 deg, the LiDAR 3 ms late, movers in the warehouse. Static points still lie on the
// surfaces with the true extrinsic and the mount; mover points mostly do not.
TEST(Lidar, ExactPointsWithMountTimeOffsetAndMovers) {
  SimConfig c;
  c.scene = "warehouse";
  c.trajectory = "legged";
  c.lidar = "velodyne_vlp16";
  c.imu_mount = "upside_down_yaw90";
  c.noise_free = true;
  c.duration_s = 3.0;
  c.static_start_s = 0.5;
  ASSERT_EQ(c.lidar_time_offset_s, 0.003);
  size_t checked = 0, movers = 0, movers_off = 0;
  const double worst = worstSurfaceDistance(c, 0, 3, &checked, &movers, &movers_off);
  EXPECT_GT(checked, 10000u);
  EXPECT_LT(worst, 2e-4);
  EXPECT_GT(movers, 20u) << "the warehouse's forklifts and pedestrians must be seen";
  EXPECT_GT(movers_off, 0.8 * movers);
}

TEST_P(EveryLidar, TimesMonotonicWithinTheScanPeriod) {
  SimConfig c = shortRecording(GetParam());
  c.noise_free = false;
  const Recording rec = simulate(c);
  ASSERT_EQ(rec.scans.size(), 20u);
  ASSERT_EQ(rec.channels.size(), rec.scans.size());
  for (size_t k = 0; k < rec.scans.size(); ++k) {
    const core::Scan& scan = rec.scans[k];
    ASSERT_EQ(rec.channels[k].ring.size(), scan.points.size());
    ASSERT_EQ(rec.channels[k].column.size(), scan.points.size());
    EXPECT_NEAR(scan.stamp, c.start_time_s + 0.1 * k, 1e-9);
    ASSERT_FALSE(scan.points.empty());
    double prev = scan.stamp;
    for (const core::TimedPoint& p : scan.points) {
      EXPECT_GE(p.t, prev);
      EXPECT_LT(p.t - scan.stamp, rec.scan_period_s);
      prev = p.t;
      const double range = p.p_lidar.norm();
      ASSERT_GT(range, rec.lidar.min_range_m);
      ASSERT_LT(range, rec.lidar.max_range_m);
    }
  }
}

TEST_P(EveryLidar, PatternSizeMatchesTheSensor) {
  const LidarModel model(GetParam());
  std::vector<LidarRay> rays;
  model.scanRays(3, rays);
  const LidarSpec& s = model.spec();
  const std::map<std::string, size_t> expected = {
      {"ouster_os1_64", 64 * 1024}, {"ouster_os1_128", 128 * 1024}, {"velodyne_vlp16", 16 * 1808},
      {"livox_avia", 24000},        {"livox_mid360", 20000},        {"hesai_xt32", 32 * 2000}};
  EXPECT_EQ(rays.size(), expected.at(GetParam()));
  for (const LidarRay& r : rays) {
    ASSERT_NEAR(r.direction_lidar.norm(), 1.0, 1e-12);
    ASSERT_LT(r.ring, s.rings);
    ASSERT_GE(r.time_in_scan_s, 0.0);
    ASSERT_LT(r.time_in_scan_s, s.scan_period_s);
  }
  std::vector<LidarRay> next;
  model.scanRays(4, next);
  const bool same = next.front().direction_lidar == rays.front().direction_lidar &&
                    next.back().direction_lidar == rays.back().direction_lidar;
  EXPECT_EQ(same, s.repetitive) << "Livox patterns must not repeat from frame to frame";
}

INSTANTIATE_TEST_SUITE_P(All, EveryLidar, ::testing::ValuesIn(lidarNames()));

TEST(Lidar, OusterColumnsAndUnknownNames) {
  EXPECT_EQ(LidarModel("ouster_os1_64", 512).spec().columns, 512);
  EXPECT_THROW(LidarModel("ouster_os1_64", 700), std::invalid_argument);
  EXPECT_THROW(LidarModel("velodyne_vlp16", 512), std::invalid_argument);
  EXPECT_THROW(LidarModel("sick_lms"), std::invalid_argument);
}

TEST(Lidar, CustomExtrinsicIsUsed) {
  SimConfig c = shortRecording("velodyne_vlp16");
  c.use_model_extrinsic = false;
  c.p_imu_lidar = Eigen::Vector3d(0.1, -0.2, 0.3);
  c.q_imu_lidar = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()));
  c.duration_s = 1.0;
  c.static_start_s = 0.0;
  c.moving_start = true;
  const Recording rec = simulate(c);
  EXPECT_EQ(rec.p_imu_lidar, c.p_imu_lidar);
  EXPECT_LT(rec.q_imu_lidar.angularDistance(c.q_imu_lidar), 1e-12);
  SimConfig ouster = shortRecording("ouster_os1_64");
  ouster.lidar_enabled = false;
  EXPECT_LT(simulate(ouster).q_imu_lidar.angularDistance(
                Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()))),
            1e-12);
}

}  // namespace
}  // namespace pointwise_lio::sim
