// Moving objects (pedestrians, cars, forklifts) that walk or drive through a scene beside its
// track, hit by the LiDAR rays at each ray's own time (so they appear in the scans and move
// between them). Their paths are fixed per scene; speeds and phases are drawn per seed. They
// keep clear of every trajectory (test/unit/sim/movers_test.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pointwise_lio/sim/scene.hpp"
#include "pointwise_lio/sim/sensor_errors.hpp"

namespace pointwise_lio::sim {

/// A path beside the track: trackPoint(theta) shifted by lateral_offset_m along the outward
/// normal, driven around (loops) or walked back and forth between theta_start and theta_end.
struct MoverPath {
  double lateral_offset_m = 0.0;  ///< outwards positive, m
  double theta_start = 0.0, theta_end = 0.0;
  bool loops = false;             ///< true: around the whole track
  bool clockwise = false;         ///< loops: against the trajectories' direction
};

struct Mover {
  MoverDescription description;
  MoverPath path;
  std::vector<Primitive> parts;   ///< in the mover frame: x forward, z up, origin on the ground
  double bound_radius = 1.0;      ///< every part within this of (0, 0, bound_z), m
  double bound_z = 1.0;
  double phase = 0.0;             ///< fraction of its cycle at t = 0, drawn per seed
  std::vector<Eigen::Vector2d> arc_xy;  ///< world xy of the path at equal steps of length
  double length_m = 0.0;                ///< of its path, m

  /// T_world_mover at trajectory time t (s since the recording start): position on the ground
  /// and heading (yaw about z).
  void pose(double t, Eigen::Vector3d& p_world, double& yaw) const;
};

/// The mover poses of one scan at fixed steps, and ray casting against them.
class MoverFrames {
 public:
  /// A ray hit of a mover: range and which mover.
  struct Hit {
    double range = 0.0;
    int mover = -1;
    float reflectivity = 0.0f;
  };
  MoverFrames(const std::vector<Mover>& movers, double t0, double span_s);
  /// Nearest hit in (min_range, max_range) at trajectory time t (within the span).
  std::optional<Hit> castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double min_range, double max_range, double t) const;

 private:
  static constexpr double kStep = 1e-3;  ///< s between tabulated poses (cars: < 5 mm error)
  const std::vector<Mover>& movers_;
  double t0_;
  std::vector<Eigen::Vector3d> p_;  ///< [step * movers + mover]
  std::vector<Eigen::Matrix3d> R_;
};

/// The movers of a scene (none when `enabled` is false), speeds and phases from `seed`.
std::vector<Mover> makeMovers(const Scene& scene, bool enabled, std::uint64_t seed);

}  // namespace pointwise_lio::sim
