// Point-to-plane ICP: recovers a known transform from 0.5 m / 10 deg off, fails gracefully on
// unrelated clouds, and its information matrix is degenerate along a corridor's axis.
#include "pointwise_lio/backend/registration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "loop_detector_test_scene.hpp"
#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::backend {
namespace {

using test::pose;

constexpr double kDeg = M_PI / 180.0;

std::vector<Eigen::Vector3f> town(unsigned seed) {
  const auto boxes = test::randomBoxes(seed, 30, 45.0, {Eigen::Vector2d::Zero()}, 5.0);
  return test::sampleScene(boxes, 45.0, 0.4, seed + 100);
}

struct Pair {
  std::vector<Eigen::Vector3f> source, target;
  Eigen::Isometry3d T_target_source;
};

/// Two independent noisy views of `world`, the source 1.2 m and 15 deg away from the target.
Pair viewPair(const std::vector<Eigen::Vector3f>& world) {
  Pair pair;
  const Eigen::Isometry3d T_world_target = pose(0.0, 0.0, 1.5, 0.0);
  const Eigen::Isometry3d T_world_source = pose(1.0, -0.7, 1.6, 15.0 * kDeg, 0.03, -0.02);
  pair.target = test::viewFrom(world, T_world_target, 40.0, 0.8, 0.02, 1);
  pair.source = test::viewFrom(world, T_world_source, 40.0, 0.4, 0.02, 2);
  pair.T_target_source = T_world_target.inverse() * T_world_source;
  return pair;
}

/// The truth moved by 0.5 m along (1, 1, 0.3)/|.| and 10 deg about a tilted axis.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& truth) {
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() =
      Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d(0.2, -0.1, 1.0).normalized()).matrix();
  offset.translation() = 0.5 * Eigen::Vector3d(1.0, 1.0, 0.3).normalized();
  return truth * offset;
}

TEST(Registration, RecoversAKnownTransform) {
  const Pair pair = viewPair(town(1));
  const auto start = std::chrono::steady_clock::now();
  const IcpResult r =
      alignPointToPlane(pair.source, pair.target, perturbed(pair.T_target_source), IcpConfig{});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const double dt = test::translationError(r.T_target_source, pair.T_target_source);
  const double dr = test::rotationErrorDeg(r.T_target_source, pair.T_target_source);
  std::printf(
      "ICP %zu -> %zu points: %d iterations, %.1f ms, error %.4f m %.4f deg, rmse %.4f "
      "m, overlap %.3f\n",
      pair.source.size(), pair.target.size(), r.iterations, ms, dt, dr, r.fitness_rmse_m,
      r.overlap);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(dt, 0.03);
  EXPECT_LT(dr, 0.1);
  EXPECT_LT(r.fitness_rmse_m, 0.05);
  EXPECT_GT(r.overlap, 0.6);
  // Information: symmetric, positive definite in an open scene.
  EXPECT_LT((r.information - r.information.transpose()).norm(), 1e-6 * r.information.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(r.information).eigenvalues()(0), 1.0);
}

TEST(Registration, IdentityStartStaysPut) {
  const auto world = town(2);
  const auto a = test::viewFrom(world, pose(0, 0, 1.5, 0), 40.0, 0.8, 0.01, 3);
  const auto b = test::viewFrom(world, pose(0, 0, 1.5, 0), 40.0, 0.4, 0.01, 4);
  const IcpResult r = alignPointToPlane(b, a, Eigen::Isometry3d::Identity(), IcpConfig{});
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.T_target_source.translation().norm(), 0.01);
  EXPECT_LT(test::rotationErrorDeg(r.T_target_source, Eigen::Isometry3d::Identity()), 0.05);
}

TEST(Registration, UnrelatedCloudsFailGracefully) {
  const Pair pair = viewPair(town(1));
  const auto other = test::viewFrom(town(9), pose(0, 0, 1.5, 0.0), 40.0, 0.4, 0.02, 5);
  const IcpResult r =
      alignPointToPlane(other, pair.target, Eigen::Isometry3d::Identity(), IcpConfig{});
  std::printf("unrelated: converged %d, rmse %.4f m, overlap %.3f\n", r.converged, r.fitness_rmse_m,
              r.overlap);
  // LoopConfig defaults: a loop needs overlap >= 0.5 and rmse <= 0.1 m.
  EXPECT_TRUE(!r.converged || r.overlap < 0.5 || r.fitness_rmse_m > 0.1);
  EXPECT_TRUE(r.T_target_source.matrix().allFinite());
}

TEST(Registration, DegenerateInputsDoNotThrow) {
  const Pair pair = viewPair(town(1));
  const IcpResult empty =
      alignPointToPlane({}, pair.target, Eigen::Isometry3d::Identity(), IcpConfig{});
  EXPECT_FALSE(empty.converged);
  EXPECT_DOUBLE_EQ(empty.overlap, 0.0);
  const IcpResult tiny = alignPointToPlane(pair.source, {{0, 0, 0}, {1, 0, 0}},
                                           Eigen::Isometry3d::Identity(), IcpConfig{});
  EXPECT_FALSE(tiny.converged);
  EXPECT_DOUBLE_EQ(tiny.overlap, 0.0);
}

/// Floor, ceiling and two walls of a 3 m wide, 3 m high corridor along x, 200 m long.
std::vector<Eigen::Vector3f> corridor(double spacing, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.5f * spacing, 0.5f * spacing);
  std::vector<Eigen::Vector3f> out;
  for (double x = -100.0; x <= 100.0; x += spacing) {
    for (double s = -1.5; s <= 1.5; s += spacing) {
      out.emplace_back(x + jitter(rng), s + jitter(rng), 0.0f);         // floor
      out.emplace_back(x + jitter(rng), s + jitter(rng), 3.0f);         // ceiling
      out.emplace_back(x + jitter(rng), -1.5f, 1.5 + s + jitter(rng));  // right wall
      out.emplace_back(x + jitter(rng), 1.5f, 1.5 + s + jitter(rng));   // left wall
    }
  }
  return out;
}

TEST(Registration, InformationIsDegenerateAlongACorridor) {
  const Eigen::Isometry3d T_world_sensor = pose(0.0, 0.0, 1.5, 0.0);
  const auto target = test::viewFrom(corridor(0.3, 1), T_world_sensor, 40.0, 1.0, 0.01, 1);
  const auto source = test::viewFrom(corridor(0.3, 2), T_world_sensor, 40.0, 0.5, 0.01, 2);
  const IcpResult r = alignPointToPlane(source, target, Eigen::Isometry3d::Identity(), IcpConfig{});
  EXPECT_GT(r.overlap, 0.8);
  // [rotation, translation]: translation along the corridor (x, index 3) is unobserved; the
  // other translations and the rotations are well observed. What x information there is comes
  // from the noise of 5-point normals (1 cm noise, ~0.3 m apart), a few % of the other axes.
  const Matrix6d& I = r.information;
  std::printf("corridor information diagonal: %.3g %.3g %.3g | %.3g %.3g %.3g\n", I(0, 0), I(1, 1),
              I(2, 2), I(3, 3), I(4, 4), I(5, 5));
  EXPECT_LT(I(3, 3), 0.05 * I(4, 4));
  EXPECT_LT(I(3, 3), 0.05 * I(5, 5));
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(I);
  EXPECT_LT(eig.eigenvalues()(0), 0.05 * eig.eigenvalues()(1));
  EXPECT_GT(std::abs(eig.eigenvectors().col(0)(3)), 0.99);  // the weak direction is x
  // The source frame convention: yaw the source by 90 deg and the weak axis becomes y.
  const Eigen::Isometry3d T_world_turned = pose(0.0, 0.0, 1.5, 90.0 * kDeg);
  const auto turned = test::viewFrom(corridor(0.3, 3), T_world_turned, 40.0, 0.5, 0.01, 3);
  const IcpResult rt =
      alignPointToPlane(turned, target, T_world_sensor.inverse() * T_world_turned, IcpConfig{});
  EXPECT_LT(rt.information(4, 4), 0.05 * rt.information(3, 3));
  EXPECT_GT(rt.information(3, 3), 0.5 * I(4, 4));
}

TEST(Registration, ValidateNamesTheParameter) {
  EXPECT_NO_THROW(IcpConfig{}.validate());
  IcpConfig bad;
  bad.knn = 2;
  EXPECT_THROW(bad.validate(), core::ConfigError);
  bad = IcpConfig{};
  bad.point_sigma_m = 0.0;
  try {
    bad.validate();
    FAIL() << "point_sigma 0 accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("point_sigma"), std::string::npos);
  }
}

}  // namespace
}  // namespace pointwise_lio::backend
