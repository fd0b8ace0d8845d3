// A synthetic world for the Backend tests: ground, perimeter walls and boxes of random sizes
// (sampled afresh for every scan), a circular trajectory, odometry with a yaw-rate drift and the
// ProcessOutputs a Pipeline would return for it (odometry at 50 Hz, a scan every 0.1 s with
// the scene's points within range in the drifted odom frame).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/core/pipeline.hpp"

namespace pointwise_lio::backend::test {

/// A parallelogram origin + a u + b v (a, b in [0, 1]) sampled at about one point per step^2.
struct Face {
  Eigen::Vector3d origin, u, v;
  double step = 0.25;
};

/// Adds a face cut into tiles of at most 10 m, so that scans skip the far ones quickly.
inline void addFace(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                    const Eigen::Vector3d& v, double step, std::vector<Face>& out) {
  const int nu = int(std::ceil(u.norm() / 10.0)), nv = int(std::ceil(v.norm() / 10.0));
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
      out.push_back({origin + u * i / nu + v * j / nv, u / nu, v / nv, step});
}

/// Ground (z = 0), walls at +-half_size and boxes kept away from the ring [r_min, r_max].
inline std::vector<Face> makeScene(double half_size, double r_min, double r_max,
                                   unsigned seed = 7) {
  std::vector<Face> faces;
  const double h = half_size;
  addFace({-h, -h, 0}, {2 * h, 0, 0}, {0, 2 * h, 0}, 0.5, faces);
  const Eigen::Vector3d up(0, 0, 3);
  addFace({-h, -h, 0}, {2 * h, 0, 0}, up, 0.3, faces);
  addFace({-h, h, 0}, {2 * h, 0, 0}, up, 0.3, faces);
  addFace({-h, -h, 0}, {0, 2 * h, 0}, up, 0.3, faces);
  addFace({h, -h, 0}, {0, 2 * h, 0}, up, 0.3, faces);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-h + 3, h - 3), size(1.0, 4.0), height(1.0, 5.0);
  for (int placed = 0, tries = 0; placed < 45 && tries < 1000; ++tries) {
    const Eigen::Vector3d c(pos(rng), pos(rng), 0.0);
    const double sx = size(rng), sy = size(rng), sz = height(rng);
    const double r = c.head<2>().norm(), reach = 0.5 * std::hypot(sx, sy);
    if (r + reach > r_min && r - reach < r_max) continue;
    const Eigen::Vector3d o = c - Eigen::Vector3d(sx / 2, sy / 2, 0);
    const Eigen::Vector3d ex(sx, 0, 0), ey(0, sy, 0), ez(0, 0, sz);
    addFace(o, ex, ez, 0.25, faces);
    addFace(o + ey, ex, ez, 0.25, faces);
    addFace(o, ey, ez, 0.25, faces);
    addFace(o + ex, ey, ez, 0.25, faces);
    addFace(o + ez, ex, ey, 0.25, faces);
    ++placed;
  }
  return faces;
}

/// A fresh random sampling of the faces within `range` (horizontal) of p_sensor, world frame,
/// with 1 cm noise along each face's normal (a LiDAR never hits the same spots twice).
inline std::vector<Eigen::Vector3d> sampleScene(const std::vector<Face>& faces,
                                                const Eigen::Vector3d& p_sensor, double range,
                                                std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  for (const Face& f : faces) {
    const Eigen::Vector3d centre = f.origin + 0.5 * (f.u + f.v);
    if ((centre - p_sensor).head<2>().norm() > range + 0.5 * (f.u + f.v).norm() + 1.0) continue;
    const Eigen::Vector3d n = f.u.cross(f.v).normalized();
    const int count = int(f.u.cross(f.v).norm() / (f.step * f.step));
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d p = f.origin + unit(rng) * f.u + unit(rng) * f.v + noise(rng) * n;
      if ((p - p_sensor).head<2>().squaredNorm() <= range * range) pts.push_back(p);
    }
  }
  return pts;
}

struct SyntheticRun {
  std::vector<double> t;                     ///< odometry times (50 Hz)
  std::vector<Eigen::Isometry3d> T_true;     ///< world <- imu
  std::vector<Eigen::Isometry3d> T_odom;     ///< odom <- imu, drifted
  std::vector<core::ProcessOutput> outputs;  ///< one per scan
};

/// Circle of `radius_m` about the origin at `speed` m/s and 1 m height; the odometry's yaw
/// drifts at `yaw_drift_deg_s`. straight = true: a straight line along +x from (-30, -20).
inline SyntheticRun makeRun(const std::vector<Face>& scene, double duration_s,
                            double yaw_drift_deg_s, bool straight = false, double radius_m = 15.0,
                            double speed = 1.5) {
  SyntheticRun run;
  const double dt = 0.02, t0 = 100.0, omega = straight ? 0.0 : speed / radius_m;
  const double drift = yaw_drift_deg_s * M_PI / 180.0;
  Eigen::Isometry3d T_odom = Eigen::Isometry3d::Identity();
  std::size_t next_sample = 0;
  const int steps = int(duration_s / dt);
  for (int k = 0; k <= steps; ++k) {
    const double s = k * dt, th = omega * s;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (straight) {
      T.translation() = Eigen::Vector3d(-30.0 + speed * s, -20.0, 1.0);
    } else {
      T.translation() = Eigen::Vector3d(radius_m * std::cos(th), radius_m * std::sin(th), 1.0);
      T.linear() = Eigen::AngleAxisd(th + M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
    }
    if (k == 0) {
      T_odom = T;
    } else {  // the true increment, turned by the drift
      const Eigen::Isometry3d inc = run.T_true.back().inverse() * T;
      Eigen::Isometry3d err = Eigen::Isometry3d::Identity();
      err.linear() = Eigen::AngleAxisd(drift * dt, Eigen::Vector3d::UnitZ()).matrix();
      T_odom = T_odom * err * inc;
    }
    run.t.push_back(t0 + s);
    run.T_true.push_back(T);
    run.T_odom.push_back(T_odom);
  }
  // Scans every 5 samples (0.1 s), each output with the odometry since the previous one.
  for (std::size_t k = 5; k < run.t.size(); k += 5) {
    core::ProcessOutput out;
    for (; next_sample <= k; ++next_sample) {
      core::Odometry o;
      o.t = run.t[next_sample];
      o.q_world_imu = Eigen::Quaterniond(run.T_odom[next_sample].linear());
      o.p_world_imu = run.T_odom[next_sample].translation();
      o.pose_covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
      out.odometry.push_back(o);
    }
    core::ScanReport scan;
    scan.t_first = run.t[k] - 0.1;
    scan.t_last = run.t[k];
    const Eigen::Isometry3d T_odom_world = run.T_odom[k] * run.T_true[k].inverse();
    std::mt19937 rng(static_cast<unsigned>(k));
    for (const Eigen::Vector3d& p : sampleScene(scene, run.T_true[k].translation(), 25.0, rng)) {
      scan.points_world.push_back((T_odom_world * p).cast<float>());
    }
    out.scans.push_back(std::move(scan));
    run.outputs.push_back(std::move(out));
  }
  return run;
}

/// Index of the odometry sample at time t.
inline std::size_t sampleAt(const SyntheticRun& run, double t) {
  return std::size_t(std::lround((t - run.t.front()) / 0.02));
}

/// The scene of the Backend tests (built once).
/// Smaller keyframes and ICP submaps than the defaults keep the tests quick.
inline BackendConfig testConfig(bool threaded) {
  BackendConfig c;
  c.enable = true;
  c.threaded = threaded;
  c.keyframe.max_points = 3000;
  c.loop.submap_keyframes = 5;
  return c;
}

/// Radius search only (the Scan Context candidates of the repetitive synthetic scene cost ICP
/// runs without changing the answer).
inline BackendConfig radiusOnly(bool threaded) {
  BackendConfig c = testConfig(threaded);
  c.loop.use_scan_context = false;
  return c;
}

inline const std::vector<Face>& scene() {
  static const std::vector<Face> s = makeScene(40.0, 11.0, 19.0);
  return s;
}

}  // namespace pointwise_lio::backend::test
