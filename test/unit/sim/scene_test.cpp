// Scenes: ray hits lie on the hit primitive's surface, the BVH returns what a brute-force
// search over all primitives returns, and the signed distances are consistent.
#include "pointwise_lio/sim/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pointwise_lio/sim/random.hpp"

namespace pointwise_lio::sim {
namespace {

Eigen::Vector3d randomDirection(Random& rng) {
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) d[i] = rng.normal();
  return d.normalized();
}

/// A random point of the scene's free space near its track, farther from every solid than the
/// rays' minimum range (0.1 m): otherwise a ray can enter a solid before its minimum range and
/// its first crossing after it is the exit (the park's thin wall lies inside this band).
Eigen::Vector3d randomFreePoint(const Scene& scene, Random& rng) {
  for (;;) {
    const double theta = 2.0 * M_PI * rng.uniform();
    const Eigen::Vector2d xy = trackPoint(scene.track(), theta, 0.9 + 0.2 * rng.uniform());
    const Eigen::Vector3d p(xy.x(), xy.y(), 0.2 + 2.5 * rng.uniform());
    if (scene.signedDistance(p) > 0.1) return p;
  }
}

class EveryScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScene, HitsLieOnTheSurfaceAndMatchBruteForce) {
  const Scene scene = makeScene(GetParam());
  Random rng(7, 0);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d origin = randomFreePoint(scene, rng);
    const Eigen::Vector3d dir = randomDirection(rng);
    const auto hit = scene.castRay(origin, dir, 0.1, 150.0);
    // Brute force over all primitives.
    double best = 150.0;
    for (const Primitive& p : scene.primitives()) {
      if (auto t = p.intersect(origin, dir, 0.1, best)) best = *t;
    }
    if (!hit) {
      EXPECT_EQ(best, 150.0) << "BVH missed a hit at " << best;
      continue;
    }
    ++hits;
    EXPECT_NEAR(hit->range, best, 1e-9);
    const Eigen::Vector3d x = origin + hit->range * dir;
    EXPECT_LT(std::abs(scene.primitives()[hit->primitive].signedDistance(x)), 1e-7);
    EXPECT_LT(std::abs(scene.signedDistance(x)), 1e-7);
    // Just before the hit the ray is still in free space.
    EXPECT_GT(scene.signedDistance(origin + (hit->range - 1e-3) * dir), 0.0);
  }
  // Most rays hit something (campus: not the sky); the sparse park is ground (half) and a few
  // trees and buildings.
  EXPECT_GT(hits, GetParam() == "park" ? 10500 : 12000);
}

TEST_P(EveryScene, HasStructureAndATrack) {
  const Scene scene = makeScene(GetParam());
  EXPECT_GE(scene.primitives().size(), 10u);
  EXPECT_GT(scene.track().half_extent.minCoeff(), 0.5);
  EXPECT_LT(scene.track().min_flight_z, scene.track().max_flight_z);
}

INSTANTIATE_TEST_SUITE_P(All, EveryScene, ::testing::ValuesIn(sceneNames()));

TEST(Primitive, SignedDistancesAndIntersections) {
  const Primitive box = Primitive::box(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3), 1,
                                       0.3, 0.2, 0.1);
  const Primitive cyl = Primitive::cylinder(Eigen::Vector2d(0, 0), 0.0, 2.0, 0.5, 1);
  const Primitive sph = Primitive::sphere(Eigen::Vector3d(0, 0, 5), 1.0, 1);
  const Primitive plane = Primitive::plane(Eigen::Vector3d(0, 0, 1), 0.0, 1);
  EXPECT_NEAR(box.signedDistance(Eigen::Vector3d(1, 2, 3)), -1.0, 1e-12);
  EXPECT_NEAR(cyl.signedDistance(Eigen::Vector3d(2, 0, 1)), 1.5, 1e-12);
  EXPECT_NEAR(cyl.signedDistance(Eigen::Vector3d(0, 0, 3)), 1.0, 1e-12);
  EXPECT_NEAR(sph.signedDistance(Eigen::Vector3d(0, 0, 8)), 2.0, 1e-12);
  EXPECT_NEAR(plane.signedDistance(Eigen::Vector3d(4, 5, -2)), -2.0, 1e-12);
  // Cylinder: side and cap hits.
  EXPECT_NEAR(*cyl.intersect(Eigen::Vector3d(-3, 0, 1), Eigen::Vector3d(1, 0, 0), 0, 10), 2.5, 1e-12);
  EXPECT_NEAR(*cyl.intersect(Eigen::Vector3d(0.1, 0, 5), Eigen::Vector3d(0, 0, -1), 0, 10), 3.0, 1e-12);
  EXPECT_FALSE(cyl.intersect(Eigen::Vector3d(-3, 0, 2.5), Eigen::Vector3d(1, 0, 0), 0, 10));
  EXPECT_NEAR(*sph.intersect(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), 0, 10), 4.0, 1e-12);
  EXPECT_FALSE(sph.intersect(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), 0, 3.9));
  EXPECT_NEAR(*plane.intersect(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0.6, -0.8), 0, 10),
              2.5, 1e-12);
}

TEST(Scene, UnknownNameThrows) { EXPECT_THROW(makeScene("moon"), std::invalid_argument); }

}  // namespace
}  // namespace pointwise_lio::sim
