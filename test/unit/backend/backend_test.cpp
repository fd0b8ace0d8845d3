// Backend on hand-made ProcessOutputs (backend_scene.hpp): keyframe spacing, identity
// correction without loops, a drifted lap corrected by its loop, threaded == unthreaded,
// GPS alignment, reset, the odometry edge information and the config checks.
#include <gtest/gtest.h>

#include <cmath>

#include "../../../src/backend/backend_internal.hpp"
#include "backend_scene.hpp"
#include "pointwise_lio/backend/backend.hpp"

namespace pointwise_lio::backend {
namespace {

/// Smaller keyframes and ICP submaps than the defaults keep the tests quick.
BackendConfig testConfig(bool threaded) {
  BackendConfig c;
  c.enable = true;
  c.threaded = threaded;
  c.keyframe.max_points = 3000;
  c.loop.submap_keyframes = 5;
  return c;
}

/// Radius search only (the Scan Context candidates of the repetitive synthetic scene cost ICP
/// runs without changing the answer).
BackendConfig radiusOnly(bool threaded) {
  BackendConfig c = testConfig(threaded);
  c.loop.scan_context = false;
  return c;
}

const std::vector<test::Face>& scene() {
  static const std::vector<test::Face> s = test::makeScene(40.0, 11.0, 19.0);
  return s;
}

void feed(Backend& backend, const test::SyntheticRun& run) {
  for (const core::ProcessOutput& out : run.outputs) backend.add(out);
  backend.waitIdle();
}

/// Position errors of the corrected keyframes and of the odometry at the last keyframe.
struct Errors {
  double corrected_last = 0.0, odometry_last = 0.0, corrected_max = 0.0, corrected_rms = 0.0;
};

Errors errors(const Backend& backend, const test::SyntheticRun& run) {
  Errors e;
  for (const CorrectedPose& kf : backend.keyframePoses()) {
    const std::size_t k = test::sampleAt(run, kf.t);
    const Eigen::Vector3d p_true = run.T_true[k].translation();
    e.corrected_last = (kf.T_map_imu.translation() - p_true).norm();
    e.odometry_last = (run.T_odom[k].translation() - p_true).norm();
    e.corrected_max = std::max(e.corrected_max, e.corrected_last);
    e.corrected_rms += e.corrected_last * e.corrected_last;
  }
  e.corrected_rms = std::sqrt(e.corrected_rms / std::max<std::size_t>(1, backend.keyframePoses().size()));
  return e;
}

TEST(Backend, KeyframesAtTheConfiguredSpacingAndNoCorrectionWithoutLoops) {
  const test::SyntheticRun run = test::makeRun(scene(), 20.0, 0.0, /*straight=*/true);
  Backend backend(testConfig(false));
  feed(backend, run);
  const auto poses = backend.keyframePoses();
  // 30 m at 1.5 m/s, a keyframe every >= 1 m, scans every 0.15 m: 30 / 1.05 .. 30 / 1.0.
  ASSERT_GE(poses.size(), 28u);
  ASSERT_LE(poses.size(), 31u);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double d = (poses[i].T_map_imu.translation() - poses[i - 1].T_map_imu.translation()).norm();
    EXPECT_GE(d, 1.0 - 1e-9);
    EXPECT_LT(d, 1.16);
    EXPECT_EQ(poses[i].id, int(i));
  }
  EXPECT_TRUE(backend.T_map_odom().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_TRUE(backend.loops().empty());
  const BackendStats s = backend.stats();
  EXPECT_EQ(s.keyframes, poses.size());
  EXPECT_EQ(s.loops_accepted, 0u);
  EXPECT_GT(s.keyframe_points, 1000u * poses.size());
  EXPECT_LE(s.keyframe_points, 6000u * poses.size());
  // correct() of an odometry pose is the pose itself.
  const Eigen::Isometry3d T = run.T_odom[300];
  EXPECT_TRUE(backend.correct(run.t[300], T).isApprox(T, 1e-12));
}

TEST(Backend, DriftedLapIsCorrectedByItsLoop) {
  // 0.05 deg/s of yaw drift over an 80 s lap of 15 m radius (1.2 laps).
  const test::SyntheticRun run = test::makeRun(scene(), 80.0, 0.05);
  Backend backend(testConfig(false));
  feed(backend, run);
  const Errors e = errors(backend, run);
  const BackendStats s = backend.stats();
  std::printf("[figures] drifted lap: %zu keyframes, %zu loops, odometry error %.3f m, "
              "corrected %.3f m (max %.3f m), %zu optimisations, last solve %.1f ms\n",
              s.keyframes, s.loops_accepted, e.odometry_last, e.corrected_last, e.corrected_max,
              s.optimizations, s.last_solve_ms);
  std::printf("[figures] loop search: %zu queries, %zu radius + %zu Scan Context candidates, "
              "%zu ICP runs, %zu rejected (fitness), %zu rejected (correction), %.0f ms total\n",
              s.loop.queries, s.loop.candidates_radius, s.loop.candidates_scan_context,
              s.loop.icp_runs, s.loop.rejected_fitness, s.loop.rejected_correction,
              s.loop.total_detect_ms);
  ASSERT_GE(s.loops_accepted, 1u);
  EXPECT_GT(e.odometry_last, 0.5) << "the test needs drift";
  EXPECT_LT(e.corrected_last, 0.25 * e.odometry_last);
  EXPECT_FALSE(backend.T_map_odom().isApprox(Eigen::Isometry3d::Identity(), 1e-6));
  // The correction applied to the latest odometry pose gives the latest corrected pose.
  const CorrectedPose last = backend.keyframePoses().back();
  const std::size_t k = test::sampleAt(run, last.t);
  EXPECT_TRUE(backend.correct(last.t, run.T_odom[k]).isApprox(last.T_map_imu, 1e-9));
  for (const LoopClosure& loop : backend.loops()) {
    EXPECT_LT(loop.match_id, loop.query_id);
    EXPECT_LE(loop.fitness_rmse_m, backend.config().loop.max_fitness_rmse_m);
  }
  // The global map: corrected clouds, thinned to the voxel.
  const auto map = backend.globalMap();
  EXPECT_GT(map.size(), 10000u);
  EXPECT_LT(map.size(), s.keyframe_points);
}

TEST(Backend, ThreadedGivesTheSameAnswerOnceIdle) {
  const test::SyntheticRun run = test::makeRun(scene(), 80.0, 0.05);
  Backend direct(radiusOnly(false)), threaded(radiusOnly(true));
  feed(direct, run);
  feed(threaded, run);
  const auto a = direct.keyframePoses(), b = threaded.keyframePoses();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].T_map_imu.isApprox(b[i].T_map_imu, 1e-9)) << "keyframe " << i;
  }
  EXPECT_EQ(direct.loops().size(), threaded.loops().size());
  EXPECT_GE(threaded.stats().loops_accepted, 1u);
  EXPECT_TRUE(direct.T_map_odom().isApprox(threaded.T_map_odom(), 1e-9));
}

TEST(Backend, ResetClearsEverythingAndTheNextRunIsTheSame) {
  const test::SyntheticRun run = test::makeRun(scene(), 80.0, 0.05);
  Backend backend(radiusOnly(true));
  feed(backend, run);
  const auto first = backend.keyframePoses();
  ASSERT_GE(backend.stats().loops_accepted, 1u);
  backend.reset();
  EXPECT_TRUE(backend.keyframePoses().empty());
  EXPECT_TRUE(backend.loops().empty());
  EXPECT_TRUE(backend.globalMap().empty());
  EXPECT_TRUE(backend.T_map_odom().isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_EQ(backend.stats().keyframes, 0u);
  EXPECT_EQ(backend.stats().keyframe_points, 0u);
  feed(backend, run);
  const auto second = backend.keyframePoses();
  ASSERT_EQ(first.size(), second.size());
  EXPECT_TRUE(first.back().T_map_imu.isApprox(second.back().T_map_imu, 1e-9));
}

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
  EXPECT_TRUE(buffer.at(13.03, 0.05));    // just past the newest: the newest pose
  EXPECT_FALSE(buffer.at(13.2, 0.05));    // too far past it
  EXPECT_FALSE(buffer.at(11.5, 0.05));    // older than the buffer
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

TEST(BackendConfig, ValidateNamesTheParameter) {
  BackendConfig c;
  EXPECT_NO_THROW(c.validate());
  c.gps.lever_arm = {0.0, 1.0};
  try {
    Backend backend(c);
    FAIL() << "a 2-value lever arm accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("backend/gps/lever_arm"), std::string::npos);
  }
  c = BackendConfig();
  c.global_map_voxel_m = -1;
  EXPECT_THROW(c.validate(), core::ConfigError);
  c = BackendConfig();
  c.keyframe.distance_m = 0;
  EXPECT_THROW(c.validate(), core::ConfigError);
  c = BackendConfig();
  c.gps.max_horizontal_sigma_m = 0;
  EXPECT_THROW(c.validate(), core::ConfigError);
}

}  // namespace
}  // namespace pointwise_lio::backend
