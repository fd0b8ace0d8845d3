// The "park" scene: a large, sparse outdoor loop where LiDAR odometry drifts measurably (for
// loop-closure tests). A ~650 m rounded-rectangle road (220 x 140 m) over flat ground; a
// feature-rich depot around the start (buildings, a wall, containers) and, along the rest of
// the road, only a few irregularly spaced trees, posts and sheds, so that the horizontal
// position and the heading are weakly constrained for long stretches.
#include <cmath>

#include "sim_internal.hpp"

namespace pointwise_lio::sim::detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

/// A fixed pseudo-random value in [0, 1) of an integer (the layout must not depend on the seed).
double hash01(int k) {
  const double x = std::sin(12.9898 * k + 78.233) * 43758.5453;
  return x - std::floor(x);
}

void addTree(std::vector<Primitive>& out, const Vector2d& xy, double height, double crown) {
  out.push_back(Primitive::cylinder(xy, 0.0, height, 0.25, 60.0f));
  out.push_back(Primitive::sphere(Vector3d(xy.x(), xy.y(), height + 0.6 * crown), crown, 90.0f));
  out.back().vegetation = true;
}

/// Heading of the track tangent at theta (counter-clockwise travel).
double tangentYaw(const TrackRegion& track, double theta) {
  const Vector2d d = trackPoint(track, theta + 1e-4) - trackPoint(track, theta - 1e-4);
  return std::atan2(d.y(), d.x());
}

/// A box beside the road at track parameter theta, `scale` times the track (outside > 1).
Primitive roadsideBox(const TrackRegion& track, double theta, double scale,
                      const Vector3d& half_extents, float reflectivity) {
  const Vector2d xy = trackPoint(track, theta, scale);
  return Primitive::box(Vector3d(xy.x(), xy.y(), half_extents.z()), half_extents, reflectivity,
                        tangentYaw(track, theta));
}

/// The depot around the start (theta in about [-0.5, 1.3] rad, the part a loop re-drives).
void addDepot(std::vector<Primitive>& p, const TrackRegion& track) {
  const double outside[][5] = {// theta, along, across, height (half sizes), reflectivity
                               {-0.45, 9, 5, 5, 120}, {-0.15, 6, 4, 3.5, 150},
                               {0.12, 10, 6, 7, 130}, {0.42, 5, 3, 2.5, 170},
                               {0.68, 12, 5, 4, 110}, {1.05, 7, 4, 6, 140}};
  for (const auto& b : outside) {
    p.push_back(roadsideBox(track, b[0], 1.2, Vector3d(b[1], b[2], b[3]), float(b[4])));
  }
  const double inside[][5] = {
      {-0.3, 8, 4, 4, 125}, {0.25, 6, 6, 8, 135}, {0.55, 3, 2, 1.3, 180}, {0.9, 10, 4, 3, 115}};
  for (const auto& b : inside) {
    p.push_back(roadsideBox(track, b[0], 0.8, Vector3d(b[1], b[2], b[3]), float(b[4])));
  }
  // A long wall and a row of containers (tilted a little against the road).
  p.push_back(roadsideBox(track, 0.3, 1.09, Vector3d(14, 0.2, 1.5), 100.0f));
  for (int k = 0; k < 4; ++k) {
    const Vector2d xy = trackPoint(track, -0.05 + 0.07 * k, 0.88);
    p.push_back(Primitive::box(Vector3d(xy.x(), xy.y(), 1.3), Vector3d(3.0, 1.2, 1.3), 160.0f,
                               0.5 + 0.3 * k));
  }
}

/// Sparse, irregular roadside objects along the rest of the road.
void addSparseRoadside(std::vector<Primitive>& p, const TrackRegion& track) {
  constexpr int kTrees = 22;
  for (int k = 0; k < kTrees; ++k) {
    const double theta = 1.4 + (2.0 * kPi - 2.0) * (k + 0.8 * hash01(k)) / kTrees;
    const double scale = (k % 2 == 0 ? 1.09 : 0.91) + 0.03 * hash01(k + 100);
    addTree(p, trackPoint(track, theta, scale), 3.5 + 2.0 * hash01(k + 200),
            1.8 + 0.8 * hash01(k + 300));
  }
  for (int k = 0; k < 9; ++k) {  // lamp posts
    const double theta = 1.6 + (2.0 * kPi - 2.4) * (k + 0.5 * hash01(k + 400)) / 9.0;
    p.push_back(Primitive::cylinder(trackPoint(track, theta, 1.06), 0.0, 5.0, 0.1, 200.0f));
  }
  for (int k = 0; k < 8; ++k) {  // bushes (foliage from the ground up)
    const double theta = 1.5 + 4.5 * (k + 0.6 * hash01(k + 500)) / 8.0;
    const double radius = 0.8 + 0.4 * hash01(k + 600);
    const Vector2d xy = trackPoint(track, theta, 1.1);
    p.push_back(Primitive::sphere(Vector3d(xy.x(), xy.y(), 0.5 * radius), radius, 70.0f));
    p.back().vegetation = true;
  }
  const double sheds[][2] = {{2.2, 1.18}, {3.4, 0.82}, {4.6, 1.2}, {5.5, 0.84}};
  for (const auto& s : sheds) {
    p.push_back(roadsideBox(track, s[0], s[1], Vector3d(4, 3, 2.2), 120.0f));
  }
}

}  // namespace

Scene makePark() {
  TrackRegion track;
  track.half_extent = Vector2d(110.0, 70.0);
  track.min_flight_z = 8.0;
  track.max_flight_z = 14.0;
  std::vector<Primitive> p;
  p.push_back(Primitive::plane(Vector3d::UnitZ(), 0.0, 35.0f));
  addDepot(p, track);
  addSparseRoadside(p, track);
  return Scene("park", std::move(p), track);
}

}  // namespace pointwise_lio::sim::detail
