// Synthetic geometry for the Scan Context, ICP and loop-detector unit tests: a ground plane and
// randomly placed, rotated boxes (buildings) and poles, sampled as points on their surfaces
// (no occlusion), and views of it from a sensor pose.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace pointwise_lio::backend::test {

struct SceneBox {
  Eigen::Vector2d center;
  Eigen::Vector2d half;  ///< half sizes in the box frame
  double yaw = 0.0;
  double height = 5.0;
};

/// `count` boxes in [-extent, extent]^2 that keep `clearance` from the points of `keep_free`.
inline std::vector<SceneBox> randomBoxes(unsigned seed, int count, double extent,
                                         const std::vector<Eigen::Vector2d>& keep_free = {},
                                         double clearance = 4.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-extent, extent), half(0.5, 6.0), yaw(-1.5, 1.5),
      height(1.0, 12.0);
  std::vector<SceneBox> boxes;
  while (static_cast<int>(boxes.size()) < count) {
    SceneBox b{{pos(rng), pos(rng)}, {half(rng), half(rng)}, yaw(rng), height(rng)};
    bool free = true;
    for (const auto& p : keep_free) {
      free = free && (p - b.center).norm() > b.half.norm() + clearance;
    }
    if (free) boxes.push_back(b);
  }
  return boxes;
}

/// Surface points, world frame, about `spacing` apart (the ground within `extent` and the roofs
/// `ground_factor` x `spacing` apart) on the ground (z = 0) and the boxes' walls and roofs.
inline std::vector<Eigen::Vector3f> sampleScene(const std::vector<SceneBox>& boxes, double extent,
                                                double spacing, unsigned seed,
                                                double ground_factor = 2.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.5 * spacing, 0.5 * spacing);
  std::uniform_real_distribution<double> ground_jitter(-0.5 * ground_factor * spacing,
                                                       0.5 * ground_factor * spacing);
  std::vector<Eigen::Vector3f> out;
  const double ground_step = ground_factor * spacing;
  for (double x = -extent; x <= extent; x += ground_step) {
    for (double y = -extent; y <= extent; y += ground_step) {
      out.emplace_back(x + ground_jitter(rng), y + ground_jitter(rng), 0.0f);
    }
  }
  for (const SceneBox& b : boxes) {
    const Eigen::Rotation2Dd R(b.yaw);
    auto add = [&](const Eigen::Vector2d& local, double z) {
      const Eigen::Vector2d xy = b.center + R * local;
      out.emplace_back(xy.x(), xy.y(), z);
    };
    for (double z = 0.2; z <= b.height; z += spacing) {
      for (double u = -b.half.x(); u <= b.half.x(); u += spacing) {
        add({u + jitter(rng) * 0.5, -b.half.y()}, z);
        add({u + jitter(rng) * 0.5, b.half.y()}, z);
      }
      for (double v = -b.half.y(); v <= b.half.y(); v += spacing) {
        add({-b.half.x(), v + jitter(rng) * 0.5}, z);
        add({b.half.x(), v + jitter(rng) * 0.5}, z);
      }
    }
    for (double u = -b.half.x(); u <= b.half.x(); u += ground_step) {
      for (double v = -b.half.y(); v <= b.half.y(); v += ground_step) add({u, v}, b.height);
    }
  }
  return out;
}

/// The world points within `radius` (horizontal) of the sensor at T_world_sensor, in the
/// sensor frame, each kept with probability `keep` and moved by Gaussian noise `sigma`.
inline std::vector<Eigen::Vector3f> viewFrom(const std::vector<Eigen::Vector3f>& world,
                                             const Eigen::Isometry3d& T_world_sensor, double radius,
                                             double keep, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma));
  const Eigen::Isometry3f T_sensor_world = T_world_sensor.inverse().cast<float>();
  const Eigen::Vector3f origin = T_world_sensor.translation().cast<float>();
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : world) {
    if ((p - origin).head<2>().norm() > radius || u(rng) > keep) continue;
    out.push_back(T_sensor_world * p + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
  }
  return out;
}

inline Eigen::Isometry3d pose(double x, double y, double z, double yaw, double pitch = 0.0,
                              double roll = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

inline double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

inline double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace pointwise_lio::backend::test
