// Backend with GPS on hand-made ProcessOutputs (backend_scene.hpp): alignment recovers the ENU
// yaw and removes the drift, too short a span stays unaligned, fixes ahead of the odometry wait;
// and the pieces of math (odometry buffer, odometry edge information, GPS covariance, ENU fit).
#include <gtest/gtest.h>

#include <cmath>

#include "../../../src/backend/backend_internal.hpp"
#include "backend_scene.hpp"
#include "pointwise_lio/backend/backend.hpp"

namespace pointwise_lio::backend {
namespace {

using test::scene;
using test::testConfig;

Eigen::Isometry3d enuFromWorld(double yaw_deg) {
  Eigen::Isometry3d T_enu_world = Eigen::Isometry3d::Identity();
  T_enu_world.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).matrix();
  T_enu_world.translation() = Eigen::Vector3d(100.0, -50.0, 5.0);
  return T_enu_world;
}

/// GPS fixes of the antenna (lever arm) at 2 Hz with noise `sigma`, in the frame T_enu_world.
void feedWithGps(Backend& backend, const test::SyntheticRun& run,
                 const Eigen::Isometry3d& T_enu_world, const Eigen::Vector3d& lever_arm,
                 double sigma) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  std::size_t next_fix = 0;
  for (const core::ProcessOutput& out : run.outputs) {
    backend.add(out);
    for (; next_fix < run.t.size() && run.t[next_fix] <= out.scans.back().t_last; next_fix += 25) {
      GpsFix fix;
      fix.t = run.t[next_fix];
      fix.p_enu = T_enu_world * (run.T_true[next_fix] * lever_arm) +
                  Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      fix.covariance_enu = Eigen::Matrix3d::Identity() * sigma * sigma;
      backend.addGps(fix);
    }
  }
  GpsFix bad;  // far too uncertain: rejected
  bad.t = run.t.back();
  bad.covariance_enu = Eigen::Matrix3d::Identity() * 100.0;
  backend.addGps(bad);
  backend.waitIdle();
}

TEST(Backend, GpsAlignmentRecoversTheYawAndCorrectsTheDrift) {
  const test::SyntheticRun run = test::makeRun(scene(), 60.0, 0.05);
  BackendConfig c = testConfig(false);
  c.loop.enable = false;  // GPS alone
  c.gps.enable = true;
  c.gps.lever_arm = {0.3, 0.0, 0.5};
  Backend backend(c);
  const Eigen::Isometry3d T_enu_world = enuFromWorld(30.0);
  feedWithGps(backend, run, T_enu_world, Eigen::Vector3d(0.3, 0.0, 0.5), 0.1);
  Eigen::Isometry3d T_map_enu;
  ASSERT_TRUE(backend.mapFromEnu(&T_map_enu));
  // map = world at the first keyframe, so T_map_enu ~ T_enu_world^-1: yaw -30 deg. (The map's
  // heading is that of the first keyframe as GPS + odometry see it: not exact.)
  const double yaw = std::atan2(T_map_enu.linear()(1, 0), T_map_enu.linear()(0, 0));
  EXPECT_NEAR(yaw * 180 / M_PI, -30.0, 1.0);
  const BackendStats s = backend.stats();
  EXPECT_EQ(s.gps_fixes_rejected, 1u);
  EXPECT_GE(s.gps_fixes_used, 115u);
  EXPECT_TRUE(s.gps_aligned);
  // Keyframe positions in ENU against the truth; the odometry's error for comparison.
  double sum = 0.0, last = 0.0, odometry_last = 0.0;
  const auto poses = backend.keyframePoses();
  for (const CorrectedPose& kf : poses) {
    const std::size_t k = test::sampleAt(run, kf.t);
    const Eigen::Vector3d p_enu_true = T_enu_world * run.T_true[k].translation();
    last = (T_map_enu.inverse() * kf.T_map_imu.translation() - p_enu_true).norm();
    odometry_last = (run.T_odom[k].translation() - run.T_true[k].translation()).norm();
    sum += last * last;
  }
  const double rms = std::sqrt(sum / poses.size());
  std::printf("[figures] GPS: yaw %.2f deg, odometry error %.3f m, ENU error %.3f m (rms %.3f m)\n",
              yaw * 180 / M_PI, odometry_last, last, rms);
  EXPECT_GT(odometry_last, 0.5);
  EXPECT_LT(last, 0.1);
  EXPECT_LT(rms, 0.06);
}

TEST(Backend, GpsWithoutEnoughSpanStaysUnaligned) {
  const test::SyntheticRun run = test::makeRun(scene(), 20.0, 0.05);
  BackendConfig c = testConfig(false);
  c.loop.enable = false;
  c.gps.enable = true;
  c.gps.min_alignment_distance_m = 50.0;  // 30 m of arc never spans it
  Backend backend(c);
  feedWithGps(backend, run, enuFromWorld(30.0), Eigen::Vector3d::Zero(), 0.1);
  EXPECT_FALSE(backend.mapFromEnu(nullptr));
  EXPECT_FALSE(backend.stats().gps_aligned);
  EXPECT_EQ(backend.stats().optimizations, 0u);
  EXPECT_TRUE(backend.T_map_odom().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST(Backend, GpsFixesAheadOfTheOdometryWaitForIt) {
  // Each fix is fed 1 s before the odometry of its time arrives (a receiver ahead of the LiDAR
  // pipeline): the same fixes are used as when they come late.
  const test::SyntheticRun run = test::makeRun(scene(), 30.0, 0.05);
  BackendConfig c = testConfig(false);
  c.loop.enable = false;
  c.gps.enable = true;
  Backend early(c), late(c);
  const Eigen::Isometry3d T_enu_world = enuFromWorld(-60.0);
  auto fixAt = [&](std::size_t k) {
    GpsFix fix;
    fix.t = run.t[k];
    fix.p_enu = T_enu_world * run.T_true[k].translation();
    fix.covariance_enu = Eigen::Matrix3d::Identity() * 0.01;
    return fix;
  };
  std::size_t next_early = 0, next_late = 0;
  for (const core::ProcessOutput& out : run.outputs) {
    const double t = out.scans.back().t_last;
    for (; next_early < run.t.size() && run.t[next_early] <= t + 1.0; next_early += 25) {
      early.addGps(fixAt(next_early));
    }
    early.add(out);
    late.add(out);
    for (; next_late < run.t.size() && run.t[next_late] <= t; next_late += 25) {
      late.addGps(fixAt(next_late));
    }
  }
  EXPECT_EQ(early.stats().gps_fixes_used, late.stats().gps_fixes_used);
  EXPECT_GE(late.stats().gps_fixes_used, 55u);
  Eigen::Isometry3d a, b;
  ASSERT_TRUE(early.mapFromEnu(&a));
  ASSERT_TRUE(late.mapFromEnu(&b));
  EXPECT_TRUE(a.isApprox(b, 1e-6));
  const double yaw = std::atan2(a.linear()(1, 0), a.linear()(0, 0)) * 180 / M_PI;
  EXPECT_NEAR(yaw, 60.0, 1.0);
}

TEST(OdometryBuffer, InterpolatesWithinTheGapAndRefusesOutside) {
  detail::OdometryBuffer buffer(1.0);
  for (int i = 0; i <= 300; ++i) {
    core::Odometry o;
    o.t = 10.0 + 0.01 * i;
    o.p_world_imu = Eigen::Vector3d(o.t, 0.0, 0.0);
    o.q_world_imu = Eigen::Quaterniond(Eigen::AngleAxisd(o.t, Eigen::Vector3d::UnitZ()));
    buffer.add(o);
    if (i == 150) buffer.add(o);  // a repeated time is ignored
  }
  EXPECT_NEAR(buffer.oldest(), 13.0 - 1.0, 0.011) << "only the last second is kept";
  const auto mid = buffer.at(12.345, 0.05);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->T_odom_imu.translation().x(), 12.345, 1e-9);
  const Eigen::Matrix3d R = mid->T_odom_imu.linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 12.345 - 4 * M_PI, 1e-9);
  EXPECT_TRUE(buffer.at(13.03, 0.05));  // just past the newest: the newest pose
  EXPECT_FALSE(buffer.at(13.2, 0.05));  // too far past it
  EXPECT_FALSE(buffer.at(11.5, 0.05));  // older than the buffer
}

TEST(BackendMath, OdometryEdgeInformationUsesTheGrowthAndTheFloors) {
  Keyframe a, b;
  b.T_odom_imu.translation() = Eigen::Vector3d(2.0, 0.0, 0.0);
  b.T_odom_imu.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  a.pose_covariance = Matrix6d::Identity() * 0.01;
  b.pose_covariance = a.pose_covariance;
  b.pose_covariance(3, 3) += 0.04;  // x position variance grows by 0.2^2 (odom frame)
  PoseGraphConfig g;
  g.odometry_min_rotation_sigma_rad = 1e-3;
  g.odometry_min_translation_sigma_m = 1e-2;
  g.odometry_drift_per_m = 0.01;
  const Matrix6d info = detail::odometryEdgeInformation(a, b, g, 1e-3);
  const Matrix6d cov = info.inverse();
  const double floor_t = 1e-4 + 4e-4;  // 0.01^2 + (0.01 * 2)^2
  // odom x is the IMU frame's -y after the 90 deg turn.
  EXPECT_NEAR(cov(4, 4), 0.04 + floor_t, 1e-9);
  EXPECT_NEAR(cov(3, 3), floor_t, 1e-9);
  EXPECT_NEAR(cov(0, 0), 1e-6 + 4e-6, 1e-12);
  // A shrinking covariance (the map pulled the filter in) leaves only the floors.
  std::swap(a.pose_covariance, b.pose_covariance);
  EXPECT_NEAR(detail::odometryEdgeInformation(a, b, g, 1e-3).inverse()(4, 4), floor_t, 1e-9);
}

TEST(BackendMath, GpsCovarianceAndAlignmentFit) {
  GpsConfig gps;
  const Eigen::Matrix3d unknown = detail::usableGpsCovariance(Eigen::Matrix3d::Zero(), gps);
  EXPECT_NEAR(unknown(0, 0), gps.default_sigma_m * gps.default_sigma_m, 1e-12);
  const Eigen::Matrix3d tiny = detail::usableGpsCovariance(Eigen::Matrix3d::Identity() * 1e-8, gps);
  EXPECT_NEAR(tiny(2, 2), gps.min_sigma_m * gps.min_sigma_m, 1e-12);
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
  c(1, 1) = 9.0;
  EXPECT_NEAR(detail::horizontalSigma(c), 3.0, 1e-12);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitZ()).matrix();
  T.translation() = Eigen::Vector3d(4, 5, 6);
  std::vector<Eigen::Vector3d> enu = {{0, 0, 0}, {10, 0, 1}, {10, 10, 2}}, map;
  for (const auto& p : enu) map.push_back(T * p);
  EXPECT_TRUE(detail::fitMapFromEnu(enu, map).isApprox(T, 1e-9));
}

}  // namespace
}  // namespace pointwise_lio::backend
