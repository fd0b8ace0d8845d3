// Smooth trajectories with exact analytic derivatives. Every coordinate is a function of a
// warped time s(t) (s = 0 during the static start, then ds/dt ramps smoothly to 1), built from
// sinusoids, smooth spin ramps and windowed sinusoids, so velocity, acceleration and angular
// rate are exact, not differenced. Orientation: R_world_imu = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pointwise_lio/sim/scene.hpp"

namespace pointwise_lio::sim {

/// f(s) = c0 + c1 s + sum of terms; derivative(order, s) is exact for order 0..3.
class ScalarFunction {
 public:
  ScalarFunction& constant(double c);
  ScalarFunction& linear(double slope);
  /// amplitude * sin(2 pi freq_hz s + phase)
  ScalarFunction& sinusoid(double amplitude, double freq_hz, double phase = 0.0);
  /// Rises smoothly by `total` over [start, start + duration]; rate = total*2/duration *
  /// sin^2(pi (s - start) / duration), so the rate peaks at 2 * total / duration.
  ScalarFunction& smoothRamp(double total, double start, double duration);
  /// amplitude * sin^2(pi tau / duration) * sin(2 pi freq_hz tau), tau = s - start, inside the
  /// window only (a burst of shaking).
  ScalarFunction& windowedSinusoid(double amplitude, double freq_hz, double start,
                                   double duration);
  double derivative(int order, double s) const;
  double operator()(double s) const { return derivative(0, s); }

 private:
  enum class Kind { kSinusoid, kRamp, kBurst };
  struct Term {
    Kind kind;
    double amplitude, omega, phase, start, duration;
  };
  double c0_ = 0.0, c1_ = 0.0;
  std::vector<Term> terms_;
};

/// s(t): 0 until static_s, then ds/dt = sin^2(pi tau / (2 ramp_s)) for tau < ramp_s, then 1
/// (tau = t - static_s). ramp_s = 0: s = tau everywhere (a moving start).
struct TimeWarp {
  double static_s = 0.0;
  double ramp_s = 0.0;
  /// {s, ds/dt, d2s/dt2} at t.
  Eigen::Vector3d evaluate(double t) const;
};

/// The motion of the body. Its frame is the IMU frame unless SimConfig::imu_mount turns the IMU
/// on the body (then the IMU's pose is q_world_imu * R_body_imu; the names keep "imu").
struct TrajectorySample {
  double t = 0.0;  ///< s since the start of the trajectory
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();      ///< m/s^2 (kinematic, no gravity)
  Eigen::Vector3d omega_imu = Eigen::Vector3d::Zero();    ///< rad/s, in the IMU frame
};

/// The parts of a trajectory, all functions of the warped time s.
struct TrajectoryShape {
  ScalarFunction path_x, path_y;    ///< the track: also sets the heading (yaw follows it)
  ScalarFunction dx, dy, z;         ///< sway / bounce / vibration added to the track; height
  ScalarFunction yaw, pitch, roll;  ///< added to the heading (and bank), rad
  double bank_gain = 0.0;  ///< roll += atan(bank_gain * lateral acceleration / g)
};

class Trajectory {
 public:
  Trajectory(TrajectoryShape shape, TimeWarp warp);
  TrajectorySample evaluate(double t) const;
  /// Pose only (cheaper): R_world_imu and p_world_imu.
  void pose(double t, Eigen::Quaterniond& q_world_imu, Eigen::Vector3d& p_world_imu) const;

 private:
  /// {yaw, pitch, roll} and their s-derivatives.
  void angles(double s, Eigen::Vector3d& angles, Eigen::Vector3d& angles_ds) const;
  TrajectoryShape shape_;
  TimeWarp warp_;
};

struct TrajectoryOptions {
  double duration_s = 20.0;
  double static_start_s = 1.0;
  bool moving_start = false;
};

/// handheld | legged | drone | aggressive | loop | long_loop | long_open, fitted to the
/// scene's track.
/// Throws std::invalid_argument for other names.
Trajectory makeTrajectory(const std::string& name, const TrackRegion& track,
                          const TrajectoryOptions& options);
std::vector<std::string> trajectoryNames();

}  // namespace pointwise_lio::sim
