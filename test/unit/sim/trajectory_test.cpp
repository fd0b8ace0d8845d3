// Trajectories: analytic derivatives match finite differences, the static start is at rest,
// the loop returns to its start, and every trajectory stays in every scene's free space.
#include "pointwise_lio/sim/trajectory.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "pointwise_lio/sim/scene.hpp"

namespace pointwise_lio::sim {
namespace {

Trajectory make(const std::string& name, const std::string& scene, double duration = 40.0,
                bool moving = false) {
  TrajectoryOptions options;
  options.duration_s = duration;
  options.moving_start = moving;
  return makeTrajectory(name, makeScene(scene).track(), options);
}

/// Rotation vector of R_a^T R_b.
Eigen::Vector3d logDelta(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::AngleAxisd aa(a.conjugate() * b);
  return aa.angle() * aa.axis();
}

TEST(ScalarFunction, DerivativesMatchFiniteDifferences) {
  ScalarFunction f;
  f.constant(0.3).linear(-0.2).sinusoid(1.5, 0.7, 0.4).smoothRamp(6.0, 1.0, 0.8)
      .windowedSinusoid(0.2, 5.0, 2.0, 0.6);
  const double h = 1e-5;
  for (double s = -0.5; s < 3.5; s += 0.0137) {
    for (int order = 0; order < 3; ++order) {
      const double fd = (f.derivative(order, s + h) - f.derivative(order, s - h)) / (2 * h);
      EXPECT_NEAR(f.derivative(order + 1, s), fd, 2e-4 * (1.0 + std::abs(fd)))
          << "order " << order + 1 << " at s = " << s;
    }
  }
  // The ramp adds exactly its total, the burst vanishes outside its window.
  EXPECT_NEAR(f(10.0) - f.derivative(0, 10.0 - 1e-9), 0.0, 1e-6);
  EXPECT_NEAR(f(5.0), 0.3 - 0.2 * 5.0 + 1.5 * std::sin(2 * M_PI * 0.7 * 5.0 + 0.4) + 6.0, 1e-12);
}

TEST(TimeWarp, RampIsSmooth) {
  TimeWarp w{1.0, 2.0};
  EXPECT_EQ(w.evaluate(0.5), Eigen::Vector3d::Zero());
  EXPECT_NEAR(w.evaluate(3.0).y(), 1.0, 1e-12);
  EXPECT_NEAR(w.evaluate(4.0).x(), 2.0, 1e-12);  // 1 s of ramp travel + 1 s at full speed
  const double h = 1e-6;
  for (double t = 0.9; t < 3.2; t += 0.01) {
    EXPECT_NEAR(w.evaluate(t).y(), (w.evaluate(t + h).x() - w.evaluate(t - h).x()) / (2 * h), 1e-6);
    EXPECT_NEAR(w.evaluate(t).z(), (w.evaluate(t + h).y() - w.evaluate(t - h).y()) / (2 * h), 1e-5);
  }
}

class EveryTrajectory : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTrajectory, DerivativesMatchFiniteDifferences) {
  const Trajectory traj = make(GetParam(), "warehouse");
  const double h = 1e-5;
  double worst_v = 0, worst_a = 0, worst_w = 0;
  for (double t = 0.0; t < 40.0; t += 0.0173) {
    const TrajectorySample c = traj.evaluate(t), m = traj.evaluate(t - h), p = traj.evaluate(t + h);
    const Eigen::Vector3d v_fd = (p.p_world_imu - m.p_world_imu) / (2 * h);
    const Eigen::Vector3d a_fd = (p.v_world - m.v_world) / (2 * h);
    const Eigen::Vector3d w_fd = (logDelta(c.q_world_imu, p.q_world_imu) -
                                  logDelta(c.q_world_imu, m.q_world_imu)) / (2 * h);
    worst_v = std::max(worst_v, (v_fd - c.v_world).norm() / (1.0 + c.v_world.norm()));
    worst_a = std::max(worst_a, (a_fd - c.a_world).norm() / (1.0 + c.a_world.norm()));
    worst_w = std::max(worst_w, (w_fd - c.omega_imu).norm() / (1.0 + c.omega_imu.norm()));
  }
  EXPECT_LT(worst_v, 1e-5);
  EXPECT_LT(worst_a, 1e-4);
  EXPECT_LT(worst_w, 1e-4);
}

TEST_P(EveryTrajectory, StaticStartIsAtRestThenMoves) {
  const Trajectory traj = make(GetParam(), "campus");
  const TrajectorySample start = traj.evaluate(0.0);
  for (double t = 0.0; t <= 1.0; t += 0.1) {
    const TrajectorySample s = traj.evaluate(t);
    EXPECT_EQ(s.v_world.norm(), 0.0);
    EXPECT_EQ(s.a_world.norm(), 0.0);
    EXPECT_EQ(s.omega_imu.norm(), 0.0);
    EXPECT_LT((s.p_world_imu - start.p_world_imu).norm(), 1e-12);
  }
  EXPECT_GT(traj.evaluate(5.0).v_world.norm(), 0.5);
  const Trajectory moving = make(GetParam(), "campus", 40.0, true);
  EXPECT_GT(moving.evaluate(0.0).v_world.norm(), 0.5);
}

TEST_P(EveryTrajectory, StaysInFreeSpaceOfEveryScene) {
  for (const std::string& scene_name : sceneNames()) {
    const Scene scene = makeScene(scene_name);
    const Trajectory traj = make(GetParam(), scene_name, 240.0);
    double clearance = 1e9;
    for (double t = 0.0; t < 240.0; t += 0.05) {
      clearance = std::min(clearance, scene.signedDistance(traj.evaluate(t).p_world_imu));
    }
    EXPECT_GT(clearance, 0.3) << GetParam() << " in " << scene_name;
  }
}

INSTANTIATE_TEST_SUITE_P(All, EveryTrajectory, ::testing::ValuesIn(trajectoryNames()));

TEST(Trajectory, LoopReturnsToItsStartAfterHundredsOfMetres) {
  for (double duration : {60.0, 200.0}) {
    const Trajectory traj = make("loop", "campus", duration);
    double length = 0.0;
    Eigen::Vector3d prev = traj.evaluate(0.0).p_world_imu;
    for (double t = 0.01; t <= duration + 1e-9; t += 0.01) {
      const Eigen::Vector3d p = traj.evaluate(t).p_world_imu;
      length += (p - prev).norm();
      prev = p;
    }
    EXPECT_GT(length, 200.0);
    const TrajectorySample a = traj.evaluate(0.0), b = traj.evaluate(duration);
    EXPECT_LT((a.p_world_imu - b.p_world_imu).norm(), 1e-6);
    EXPECT_LT(logDelta(a.q_world_imu, b.q_world_imu).norm(), 1e-6);
  }
}

TEST(Trajectory, AggressiveSpinsPeakNear60RadPerSecond) {
  const Trajectory traj = make("aggressive", "warehouse", 20.0);
  double peak = 0.0, peak_accel = 0.0;
  for (double t = 0.0; t < 20.0; t += 0.001) {
    const TrajectorySample s = traj.evaluate(t);
    peak = std::max(peak, s.omega_imu.norm());
    peak_accel = std::max(peak_accel, s.a_world.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(peak, 55.0);
  EXPECT_LT(peak, 70.0);
  EXPECT_GT(peak_accel, 78.45) << "shaking should exceed an 8 g accelerometer";
}

TEST(Trajectory, UnknownNameThrows) {
  EXPECT_THROW(make("teleport", "campus"), std::invalid_argument);
}

}  // namespace
}  // namespace pointwise_lio::sim
