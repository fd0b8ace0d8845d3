// The named trajectories. Each follows the scene's track (counter-clockwise from
// trackPoint(theta = 0)) at its own speed, with its own height and small motions on top.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double trackLength(const TrackRegion& track) {
  double length = 0.0;
  constexpr int kSteps = 4000;
  Eigen::Vector2d prev = trackPoint(track, 0.0);
  for (int i = 1; i <= kSteps; ++i) {
    const Eigen::Vector2d p = trackPoint(track, 2.0 * kPi * i / kSteps);
    length += (p - prev).norm();
    prev = p;
  }
  return length;
}

/// The track as analytic functions with `laps_per_s` laps per unit of s (see trackPoint).
void setTrack(TrajectoryShape& shape, const TrackRegion& track, double laps_per_s) {
  const double a = kTrackSquareness;
  const double hx = track.half_extent.x() / (1 - a), hy = track.half_extent.y() / (1 - a);
  shape.path_x.constant(track.center.x())
      .sinusoid(hx, laps_per_s, 0.5 * kPi)           // cos(theta)
      .sinusoid(hx * a, 3 * laps_per_s, -0.5 * kPi);  // -a cos(3 theta)
  shape.path_y.constant(track.center.y())
      .sinusoid(hy, laps_per_s)
      .sinusoid(hy * a, 3 * laps_per_s);
}

void handheld(TrajectoryShape& t) {
  t.z.constant(1.4).sinusoid(0.025, 1.9).sinusoid(0.01, 0.23);
  t.dx.sinusoid(0.05, 0.95);
  t.dy.sinusoid(0.04, 0.95, 1.3);
  t.yaw.sinusoid(0.15, 0.21).sinusoid(0.04, 0.95, 0.5);
  t.pitch.constant(-0.06).sinusoid(0.05, 0.37, 1.0).sinusoid(0.015, 1.9);
  t.roll.sinusoid(0.06, 0.29, 2.0).sinusoid(0.03, 0.95);
}

/// Spot-like trot: ~2 Hz gait bounce and sway, 19-33 Hz body vibration.
void legged(TrajectoryShape& t) {
  t.z.constant(0.55).sinusoid(0.012, 2.0).sinusoid(0.00015, 27.0);
  t.dx.sinusoid(0.0001, 33.0);
  t.dy.sinusoid(0.008, 1.0);
  t.yaw.sinusoid(0.03, 1.0, 0.4);
  t.pitch.sinusoid(0.01, 2.0, 0.7).sinusoid(0.002, 19.0);
  t.roll.sinusoid(0.015, 1.0).sinusoid(0.002, 23.0);
}

/// Banked (coordinated) turns, altitude changes, forward lean.
void drone(TrajectoryShape& t, const TrackRegion& track) {
  const double mid = 0.5 * (track.min_flight_z + track.max_flight_z);
  const double half = 0.5 * (track.max_flight_z - track.min_flight_z);
  t.z.constant(mid).sinusoid(0.7 * half, 0.04, -0.5 * kPi).sinusoid(0.1 * half, 0.3);
  t.bank_gain = 1.0;
  t.pitch.constant(-0.08).sinusoid(0.03, 0.13);
  t.yaw.sinusoid(0.1, 0.07);
  t.roll.sinusoid(0.02, 0.5);
}

/// Spins about yaw, roll and pitch in turn (62.8, 50.3, 50.3 rad/s peaks, whole turns) and
/// shaking bursts (~100 m/s^2 peaks), over a slow walk.
void aggressive(TrajectoryShape& t, double s_end) {
  handheld(t);
  for (int k = 0; 2.0 + 4.0 * k + 1.0 < s_end; ++k) {
    const double start = 2.0 + 4.0 * k;
    switch (k % 3) {
      case 0: t.yaw.smoothRamp(10.0 * kPi, start, 1.0); break;
      case 1: t.roll.smoothRamp(8.0 * kPi, start, 1.0); break;
      default: t.pitch.smoothRamp(8.0 * kPi, start, 1.0); break;
    }
    const double shake = start + 2.0;
    if (shake + 0.75 < s_end) {
      t.dx.windowedSinusoid(0.04, 8.0, shake, 0.75);
      t.dy.windowedSinusoid(0.03, 7.0, shake, 0.75);
      t.z.windowedSinusoid(0.02, 9.0, shake, 0.75);
    }
  }
}

/// Periodic over the recording so that the end pose equals the start pose.
void loop(TrajectoryShape& t, double s_end) {
  auto periodic = [s_end](double freq_hz) {
    return std::max(1.0, std::round(freq_hz * s_end)) / s_end;
  };
  t.z.constant(1.2).sinusoid(0.02, periodic(1.8));
  t.pitch.sinusoid(0.03, periodic(0.3));
  t.roll.sinusoid(0.03, periodic(0.4));
}

/// A car-roof sensor: 1.9 m high, suspension bounce and small pitch/roll, lane weaving.
void vehicle(TrajectoryShape& t) {
  t.z.constant(1.9).sinusoid(0.015, 1.3).sinusoid(0.005, 3.1, 0.7);
  t.dy.sinusoid(0.3, 0.031, 0.4);
  t.yaw.sinusoid(0.02, 0.13, 1.1);
  t.pitch.sinusoid(0.012, 0.7, 0.2).sinusoid(0.004, 2.3);
  t.roll.sinusoid(0.015, 0.45, 1.4).sinusoid(0.004, 2.9);
}

/// Laps of the track driven by long_loop (one lap, then the first part again) and long_open
/// (never back where it was).
constexpr double kLongLoopLaps = 1.2;
constexpr double kLongOpenLaps = 0.7;

}  // namespace

std::vector<std::string> trajectoryNames() {
  return {"handheld", "legged", "drone", "aggressive", "loop", "long_loop", "long_open"};
}

Trajectory makeTrajectory(const std::string& name, const TrackRegion& track,
                          const TrajectoryOptions& options) {
  TimeWarp warp;
  if (!options.moving_start) {
    warp.static_s = options.static_start_s;
    warp.ramp_s = 2.0;
  }
  const double s_end = warp.evaluate(options.duration_s).x();
  if (s_end <= 0.0) {
    throw std::invalid_argument("duration: must exceed the static start");
  }
  const double length = trackLength(track);
  TrajectoryShape shape;
  double speed = 1.3;
  if (name == "handheld") {
    handheld(shape);
  } else if (name == "legged") {
    legged(shape);
    speed = 1.0;
  } else if (name == "drone") {
    drone(shape, track);
    speed = 5.0;
  } else if (name == "aggressive") {
    aggressive(shape, s_end);
    speed = 1.5;
  } else if (name == "loop") {
    loop(shape, s_end);
    speed = length / s_end;  // exactly one lap over the recording
  } else if (name == "long_loop" || name == "long_open") {
    vehicle(shape);
    speed = (name == "long_loop" ? kLongLoopLaps : kLongOpenLaps) * length / s_end;
  } else {
    throw std::invalid_argument("trajectory: unknown name '" + name +
                                "' (handheld, legged, drone, aggressive, loop, long_loop, "
                                "long_open)");
  }
  setTrack(shape, track, speed / length);
  return Trajectory(std::move(shape), warp);
}

}  // namespace pointwise_lio::sim
