// The named scenes. Layouts are fixed (independent of the seed) so that every recording of a
// scene shows the same world. Obstacles keep clear of the track (see trackPoint) so that every
// trajectory stays in free space; test/unit/sim/scene_test.cpp checks the clearance.
#include <cmath>
#include <stdexcept>

#include "pointwise_lio/sim/scene.hpp"
#include "sim_internal.hpp"

namespace pointwise_lio::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

void addTree(std::vector<Primitive>& out, const Vector2d& xy, double height, double crown) {
  out.push_back(Primitive::cylinder(xy, 0.0, height, 0.22, 60.0f));
  out.push_back(Primitive::sphere(Vector3d(xy.x(), xy.y(), height + 0.6 * crown), crown, 90.0f));
  out.back().vegetation = true;
}

/// A bush: foliage from the ground up (a sphere sunk into it).
void addBush(std::vector<Primitive>& out, const Vector2d& xy, double radius) {
  out.push_back(Primitive::sphere(Vector3d(xy.x(), xy.y(), 0.5 * radius), radius, 70.0f));
  out.back().vegetation = true;
}

/// Outdoor campus: buildings inside and outside a 304 m loop, trees, bushes, curbs, lamp
/// posts, ramps and embankments (tilted boxes) for uneven ground.
Scene makeCampus() {
  TrackRegion track;
  track.half_extent = Vector2d(50.0, 35.0);
  track.min_flight_z = 3.0;
  track.max_flight_z = 9.0;
  std::vector<Primitive> p;
  p.push_back(Primitive::plane(Vector3d::UnitZ(), 0.0, 35.0f));
  // Inner block of four buildings and a low pavilion, slightly rotated.
  p.push_back(Primitive::box(Vector3d(-18, 11, 6), Vector3d(12, 7, 6), 120.0f, 0.04));
  p.push_back(Primitive::box(Vector3d(17, 12, 9), Vector3d(11, 6.5, 9), 140.0f, -0.03));
  p.push_back(Primitive::box(Vector3d(-16, -12, 4.5), Vector3d(10, 7, 4.5), 110.0f, 0.02));
  p.push_back(Primitive::box(Vector3d(18, -11, 12), Vector3d(10, 6, 12), 150.0f, 0.0));
  p.push_back(Primitive::box(Vector3d(0, 0, 1.5), Vector3d(3, 2, 1.5), 80.0f, 0.3));
  // Outer ring of buildings beyond the track, with streets between them.
  const double outer[][6] = {{-45, 52, 20, 8, 10, 0.00}, {5, 54, 18, 9, 15, 0.02},
                             {48, 50, 15, 7, 7, -0.05}, {-40, -52, 22, 8, 8, 0.03},
                             {10, -55, 16, 9, 20, 0.0}, {50, -51, 12, 7, 11, 0.04},
                             {72, 0, 8, 25, 9, 0.0},    {-73, 10, 9, 20, 13, -0.02},
                             {-70, -30, 7, 8, 6, 0.1}};
  for (const auto& b : outer) {
    p.push_back(Primitive::box(Vector3d(b[0], b[1], b[4]), Vector3d(b[2], b[3], b[4]), 130.0f,
                               b[5]));
  }
  // Trees and lamp posts on both sides of the track, curbs just outside it.
  for (int k = 0; k < 24; ++k) {
    const double theta = 2.0 * kPi * (k + 0.5) / 24.0;
    addTree(p, trackPoint(track, theta, 1.13), 3.0 + 0.15 * (k % 5), 1.6 + 0.1 * (k % 3));
    if (k % 3 == 0) {
      p.push_back(Primitive::cylinder(trackPoint(track, theta + 0.1, 0.9), 0.0, 4.5, 0.08, 200));
    }
  }
  for (int k = 0; k < 10; ++k) {  // bushes beyond the trees
    addBush(p, trackPoint(track, 2.0 * kPi * (k + 0.25) / 10.0, 1.21), 0.7 + 0.1 * (k % 4));
  }
  p.push_back(Primitive::box(Vector3d(0, 39.5, 0.075), Vector3d(30, 0.15, 0.075), 60.0f));
  p.push_back(Primitive::box(Vector3d(0, -39.5, 0.075), Vector3d(30, 0.15, 0.075), 60.0f));
  // Uneven ground: ramps and embankments off the track.
  p.push_back(Primitive::box(Vector3d(-5, -45, 0.0), Vector3d(8, 4, 0.3), 45.0f, 0.0, 0.08));
  p.push_back(Primitive::box(Vector3d(30, 45, 0.0), Vector3d(6, 3, 0.3), 45.0f, 0.5, -0.1, 0.05));
  p.push_back(Primitive::box(Vector3d(85, -30, -2.0), Vector3d(20, 25, 4.0), 40.0f, 0.0, 0.15));
  p.push_back(Primitive::box(Vector3d(-90, 45, -3.0), Vector3d(25, 20, 4.0), 40.0f, 0.0, 0.0,
                             0.12));
  return Scene("campus", std::move(p), track);
}

/// Indoor warehouse: walls, ceiling with beams, rack rows inside the loop, racks along the
/// walls, pillars and pallets.
Scene makeWarehouse() {
  TrackRegion track;
  track.half_extent = Vector2d(23.0, 14.0);
  track.min_flight_z = 2.0;
  track.max_flight_z = 4.0;
  std::vector<Primitive> p;
  p.push_back(Primitive::plane(Vector3d::UnitZ(), 0.0, 30.0f));
  p.push_back(Primitive::boxFromCorners(Vector3d(-31, -21, 0), Vector3d(-30, 21, 10.5), 100));
  p.push_back(Primitive::boxFromCorners(Vector3d(30, -21, 0), Vector3d(31, 21, 10.5), 100));
  p.push_back(Primitive::boxFromCorners(Vector3d(-31, 20, 0), Vector3d(31, 21, 10.5), 100));
  p.push_back(Primitive::boxFromCorners(Vector3d(-31, -21, 0), Vector3d(31, -20, 10.5), 100));
  p.push_back(Primitive::boxFromCorners(Vector3d(-31, -21, 10), Vector3d(31, 21, 10.5), 70));
  for (int k = -4; k <= 4; ++k) {  // ceiling beams
    p.push_back(Primitive::boxFromCorners(Vector3d(6.5 * k - 0.2, -20, 9.3),
                                          Vector3d(6.5 * k + 0.2, 20, 10), 90));
  }
  for (double y : {-7.5, -2.5, 2.5, 7.5}) {  // rack rows inside the loop, with uprights
    p.push_back(Primitive::boxFromCorners(Vector3d(-14, y - 0.6, 0.1), Vector3d(14, y + 0.6, 5),
                                          110));
    for (int k = 0; k <= 10; ++k) {
      const double x = -14.0 + 2.8 * k;
      p.push_back(Primitive::boxFromCorners(Vector3d(x - 0.08, y - 0.7, 0), Vector3d(x + 0.08,
                                            y + 0.7, 5.3), 180));
    }
  }
  for (double y : {-19.2, 19.2}) {  // racks along the long walls
    for (int k = -2; k <= 2; ++k) {
      p.push_back(Primitive::boxFromCorners(Vector3d(11 * k - 4.5, y - 0.75, 0),
                                            Vector3d(11 * k + 4.5, y + 0.75, 6.0), 120));
    }
  }
  for (double x : {-27.5, 27.5}) {  // pillars beyond the track ends
    for (double y : {-12.0, 0.0, 12.0}) {
      p.push_back(Primitive::cylinder(Vector2d(x, y), 0, 10, 0.3, 160));
    }
  }
  for (double x : {-15.0, -5.0, 5.0, 15.0}) {
    for (double y : {-16.8, 16.8}) {
      p.push_back(Primitive::cylinder(Vector2d(x, y), 0, 10, 0.3, 160));
    }
  }
  const double pallets[][3] = {{-26, -17, 0.4}, {25, 17, 0.7}, {-25, 16, 1.0}, {26, -16, 0.5}};
  for (const auto& b : pallets) {
    p.push_back(Primitive::box(Vector3d(b[0], b[1], b[2]), Vector3d(0.6, 0.5, b[2]), 90, 0.3));
  }
  return Scene("warehouse", std::move(p), track);
}

/// A 120 m corridor: featureless walls, floor and ceiling along its axis (x), a little
/// structure at its ends only. Geometrically degenerate along x in its middle.
Scene makeCorridor() {
  TrackRegion track;
  track.half_extent = Vector2d(53.0, 0.6);
  track.min_flight_z = 1.2;
  track.max_flight_z = 1.9;
  std::vector<Primitive> p;
  p.push_back(Primitive::plane(Vector3d::UnitZ(), 0.0, 40.0f));
  p.push_back(Primitive::plane(-Vector3d::UnitZ(), -3.0, 60.0f));  // ceiling at z = 3
  p.push_back(Primitive::boxFromCorners(Vector3d(-61, 1.5, 0), Vector3d(61, 1.8, 3), 100));
  p.push_back(Primitive::boxFromCorners(Vector3d(-61, -1.8, 0), Vector3d(61, -1.5, 3), 100));
  p.push_back(Primitive::boxFromCorners(Vector3d(60, -1.8, 0), Vector3d(60.3, 1.8, 3), 120));
  p.push_back(Primitive::boxFromCorners(Vector3d(-60.3, -1.8, 0), Vector3d(-60, 1.8, 3), 120));
  for (double s : {-1.0, 1.0}) {  // end structure: cabinet, pipe, door frame, bin
    p.push_back(Primitive::boxFromCorners(Vector3d(s * 59.4 - 0.6, 0.6, 0),
                                          Vector3d(s * 59.4 + 0.6, 1.5, 1.9), 150));
    p.push_back(Primitive::cylinder(Vector2d(s * 57.5, -1.35), 0, 3, 0.12, 200));
    p.push_back(Primitive::boxFromCorners(Vector3d(s * 56.0 - 0.1, 1.3, 0),
                                          Vector3d(s * 56.0 + 0.1, 1.5, 2.2), 180));
    p.push_back(Primitive::box(Vector3d(s * 58.8, -1.0, 0.45), Vector3d(0.3, 0.3, 0.45), 90, 0.4));
  }
  return Scene("corridor", std::move(p), track);
}

}  // namespace

Eigen::Vector2d trackPoint(const TrackRegion& track, double theta, double scale) {
  const double a = kTrackSquareness;
  const Vector2d u((std::cos(theta) - a * std::cos(3 * theta)) / (1 - a),
                   (std::sin(theta) + a * std::sin(3 * theta)) / (1 - a));
  return track.center + scale * track.half_extent.cwiseProduct(u);
}

std::vector<std::string> sceneNames() { return {"campus", "warehouse", "corridor", "park"}; }

Scene makeScene(const std::string& name) {
  if (name == "campus") return makeCampus();
  if (name == "warehouse") return makeWarehouse();
  if (name == "corridor") return makeCorridor();
  if (name == "park") return detail::makePark();
  throw std::invalid_argument("scene: unknown name '" + name +
                              "' (campus, warehouse, corridor, park)");
}

}  // namespace pointwise_lio::sim
