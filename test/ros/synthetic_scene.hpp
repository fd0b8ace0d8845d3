// Test helper: an analytic trajectory in a room with pillars, exact IMU samples of it and a
// 16-beam spinning LiDAR ray-cast against the room, each point at its own time. Shared by the
// bag writer (make_test_bag.cpp) and the rostest checkers (ground truth).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pointwise_lio::test {

struct SceneSettings {
  double t0 = 100.0;             ///< s, first sample time
  double static_s = 1.5;         ///< s at rest before moving
  double imu_rate_hz = 200.0;
  double scan_period_s = 0.1;
  int beams = 16;                ///< -15 .. +15 deg
  int azimuth_steps = 360;       ///< points per beam and sweep
  Eigen::Vector3d p_imu_lidar{0.05, 0.0, 0.1};  ///< T_imu_lidar translation (identity rotation)
  double gravity = 9.81;
};

struct Pose {
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
};

// f = a (1 - cos(w tau)) and its derivatives: smooth from rest.
inline double bump(double a, double w, double tau) { return a * (1.0 - std::cos(w * tau)); }
inline double bumpDd(double a, double w, double tau) { return a * w * w * std::cos(w * tau); }

inline double motionTime(const SceneSettings& s, double t) {
  return std::max(0.0, t - s.t0 - s.static_s);
}

inline Pose groundTruth(const SceneSettings& s, double t) {
  const double tau = motionTime(s, t);
  Pose pose;
  pose.p_world_imu = {bump(2.0, 0.4, tau), bump(0.6, 0.6, tau), bump(0.2, 0.8, tau)};
  const double yaw = bump(0.6, 0.5, tau), pitch = bump(0.06, 0.7, tau), roll = bump(0.08, 0.9, tau);
  pose.R_world_imu = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
  return pose;
}

inline Eigen::Vector3d accelWorld(const SceneSettings& s, double t) {
  const double tau = motionTime(s, t);
  if (t - s.t0 < s.static_s) return Eigen::Vector3d::Zero();
  return {bumpDd(2.0, 0.4, tau), bumpDd(0.6, 0.6, tau), bumpDd(0.2, 0.8, tau)};
}

/// Exact gyro (rad/s) and specific force (m/s^2) in the IMU frame.
inline void imuAt(const SceneSettings& s, double t, Eigen::Vector3d& gyro, Eigen::Vector3d& acc) {
  const double h = 1e-5;
  const Eigen::Matrix3d R_minus = groundTruth(s, t - h).R_world_imu;
  const Eigen::Matrix3d R_plus = groundTruth(s, t + h).R_world_imu;
  const Eigen::AngleAxisd delta(R_minus.transpose() * R_plus);
  gyro = t - s.t0 < s.static_s + h ? Eigen::Vector3d::Zero().eval()
                                   : (delta.axis() * delta.angle() / (2.0 * h)).eval();
  const Pose pose = groundTruth(s, t);
  acc = pose.R_world_imu.transpose() * (accelWorld(s, t) + Eigen::Vector3d(0, 0, s.gravity));
}

struct Box {
  Eigen::Vector3d min, max;
};

inline const Box& room() {
  static const Box box{{-8.0, -7.0, -1.5}, {12.0, 9.0, 2.5}};
  return box;
}

inline const std::vector<Box>& obstacles() {
  // Floor and ceiling are near enough for the +-15 deg beams to see both (z observability).
  static const std::vector<Box> boxes = {{{3.0, 3.0, -1.5}, {4.0, 4.0, 2.5}},
                                         {{-4.0, -5.0, -1.5}, {-3.0, -4.0, 2.5}},
                                         {{6.0, -4.0, -1.5}, {7.0, -3.0, 2.5}},
                                         {{0.0, 5.0, -1.5}, {2.0, 6.0, -0.5}},
                                         {{-6.0, 2.0, -1.5}, {-5.0, 3.5, 1.0}}};
  return boxes;
}

/// Distance along the unit ray (o, d) to the first surface: room walls from inside, obstacles
/// from outside.
inline double castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {  // room: exit distance
    if (std::abs(d[k]) < 1e-12) continue;
    const double wall = d[k] > 0 ? room().max[k] : room().min[k];
    best = std::min(best, (wall - o[k]) / d[k]);
  }
  for (const Box& box : obstacles()) {  // slab test, entry distance
    double t_near = -std::numeric_limits<double>::infinity();
    double t_far = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-12) {
        if (o[k] < box.min[k] || o[k] > box.max[k]) t_near = t_far + 1.0;
        continue;
      }
      double t1 = (box.min[k] - o[k]) / d[k], t2 = (box.max[k] - o[k]) / d[k];
      if (t1 > t2) std::swap(t1, t2);
      t_near = std::max(t_near, t1);
      t_far = std::min(t_far, t2);
    }
    if (t_near <= t_far && t_near > 0.0) best = std::min(best, t_near);
  }
  return best;
}

struct LidarPoint {
  Eigen::Vector3f p_lidar;
  double t;
  int ring;
};

/// One sweep starting at t_start, points in the LiDAR frame.
inline std::vector<LidarPoint> sweep(const SceneSettings& s, double t_start) {
  std::vector<LidarPoint> points;
  points.reserve(static_cast<std::size_t>(s.beams) * s.azimuth_steps);
  for (int a = 0; a < s.azimuth_steps; ++a) {
    const double t = t_start + s.scan_period_s * a / s.azimuth_steps;
    const Pose pose = groundTruth(s, t);
    const Eigen::Vector3d origin = pose.p_world_imu + pose.R_world_imu * s.p_imu_lidar;
    const double azimuth = 2.0 * M_PI * a / s.azimuth_steps;
    for (int b = 0; b < s.beams; ++b) {
      const double elevation = (-15.0 + 30.0 * b / (s.beams - 1)) * M_PI / 180.0;
      const Eigen::Vector3d dir_lidar(std::cos(elevation) * std::cos(azimuth),
                                      std::cos(elevation) * std::sin(azimuth),
                                      std::sin(elevation));
      const double range = castRay(origin, pose.R_world_imu * dir_lidar);
      if (!std::isfinite(range) || range > 100.0) continue;
      points.push_back({(dir_lidar * range).cast<float>(), t, b});
    }
  }
  return points;
}

}  // namespace pointwise_lio::test
