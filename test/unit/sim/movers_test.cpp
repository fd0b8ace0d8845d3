// Movers keep clear of every trajectory in every scene and of the static solids; their paths
// keep their speed; poses are the same for the same seed.
#include "pointwise_lio/sim/movers.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::sim {
namespace {

/// Distance from world point x to the mover's surface at time t (negative inside).
double moverDistance(const Mover& m, double t, const Eigen::Vector3d& x) {
  Eigen::Vector3d p;
  double yaw = 0.0;
  m.pose(t, p, yaw);
  const Eigen::Vector3d local = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * (x - p);
  double d = 1e9;
  for (const Primitive& part : m.parts) d = std::min(d, part.signedDistance(local));
  return d;
}

class EveryScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScene, MoversKeepClearOfEveryTrajectory) {
  const Scene scene = makeScene(GetParam());
  const std::vector<Mover> movers = makeMovers(scene, true, 1);
  ASSERT_FALSE(movers.empty());
  TrajectoryOptions options;
  options.duration_s = 120.0;
  double closest = 1e9;
  for (const std::string& name : trajectoryNames()) {
    const Trajectory traj = makeTrajectory(name, scene.track(), options);
    for (double t = 0.0; t <= options.duration_s; t += 0.05) {
      Eigen::Quaterniond q;
      Eigen::Vector3d p;
      traj.pose(t, q, p);
      for (const Mover& m : movers) {
        const double d = moverDistance(m, t, p);
        closest = std::min(closest, d);
        ASSERT_GT(d, 0.3) << GetParam() << " " << name << " " << m.description.kind << " t " << t;
      }
    }
  }
  std::printf("%s: %zu movers, closest to a trajectory %.2f m\n", GetParam().c_str(),
              movers.size(), closest);
}

TEST_P(EveryScene, MoversStayOutOfTheStaticSolids) {
  const Scene scene = makeScene(GetParam());
  for (const Mover& m : makeMovers(scene, true, 1)) {
    for (double t = 0.0; t <= 240.0; t += 0.25) {
      Eigen::Vector3d p;
      double yaw = 0.0;
      m.pose(t, p, yaw);
      const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (const Primitive& part : m.parts) {  // the box corners (spheres: their centre)
        for (int corner = 0; corner < 8; ++corner) {
          Eigen::Vector3d local = part.center;
          if (part.type == PrimitiveType::kBox) {
            for (int i = 0; i < 3; ++i) {
              local[i] += ((corner >> i) & 1 ? 1.0 : -1.0) * part.half_extents[i];
            }
          }
          const Eigen::Vector3d x = R * local + p;
          ASSERT_GT(scene.signedDistance(x), -0.01)
              << GetParam() << " " << m.description.kind << " at t " << t << ": " << x.transpose();
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, EveryScene, ::testing::ValuesIn(sceneNames()));

TEST(Movers, KeepTheirSpeedAndDependOnTheSeed) {
  const Scene scene = makeScene("campus");
  const std::vector<Mover> a = makeMovers(scene, true, 1), b = makeMovers(scene, true, 2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(makeMovers(scene, false, 1).empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NE(a[i].description.speed_m_s, b[i].description.speed_m_s);
    if (!a[i].path.loops) continue;  // loops: constant speed along the path
    Eigen::Vector3d p0, p1;
    double yaw = 0.0;
    a[i].pose(10.0, p0, yaw);
    a[i].pose(10.1, p1, yaw);
    const double speed = a[i].description.speed_m_s;
    EXPECT_NEAR((p1 - p0).norm() / 0.1, speed, 0.02 * speed);
  }
}

}  // namespace
}  // namespace pointwise_lio::sim
