// Moving objects: their shapes, their paths per scene, their poses over time, ray casting.
// A path is the track shifted sideways (constant lateral offset along the outward normal),
// parametrised by length so that a mover keeps its speed; back-and-forth walks follow
// s(t) = L (1 - cos(2 pi t / T)) / 2 with T = 2 L / v (mean speed v, smooth turnarounds).
#include "pointwise_lio/sim/movers.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pointwise_lio/sim/random.hpp"

namespace pointwise_lio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kMoverStream = 8;
constexpr int kArcSteps = 2048;

using Eigen::Vector3d;

Eigen::Vector2d pathPoint(const TrackRegion& track, const MoverPath& path, double theta) {
  const Eigen::Vector2d tangent =
      (trackPoint(track, theta + 1e-4) - trackPoint(track, theta - 1e-4)).normalized();
  const Eigen::Vector2d outward(tangent.y(), -tangent.x());  // right of counter-clockwise travel
  return trackPoint(track, theta) + path.lateral_offset_m * outward;
}

Mover pedestrian() {
  Mover m;
  m.description.kind = "pedestrian";
  m.parts.push_back(Primitive::box(Vector3d(0, 0, 0.72), Vector3d(0.13, 0.2, 0.72), 60.0f));
  m.parts.push_back(Primitive::sphere(Vector3d(0, 0, 1.6), 0.12, 70.0f));
  m.bound_z = 0.85, m.bound_radius = 0.95;
  return m;
}

Mover car() {
  Mover m;
  m.description.kind = "car";
  m.parts.push_back(Primitive::box(Vector3d(0, 0, 0.7), Vector3d(2.2, 0.9, 0.4), 150.0f));
  m.parts.push_back(Primitive::box(Vector3d(-0.2, 0, 1.38), Vector3d(1.2, 0.85, 0.28), 110.0f));
  m.bound_z = 0.9, m.bound_radius = 2.6;
  return m;
}

Mover forklift() {
  Mover m;
  m.description.kind = "forklift";
  m.parts.push_back(Primitive::box(Vector3d(0, 0, 0.7), Vector3d(1.1, 0.55, 0.6), 120.0f));
  m.parts.push_back(Primitive::box(Vector3d(1.2, 0, 1.2), Vector3d(0.08, 0.45, 1.1), 180.0f));
  m.parts.push_back(Primitive::box(Vector3d(-0.2, 0, 2.1), Vector3d(0.6, 0.55, 0.04), 160.0f));
  m.bound_z = 1.2, m.bound_radius = 1.9;
  return m;
}

void add(std::vector<Mover>& out, Mover m, double offset, double theta_start, double theta_end,
         bool loops = false, bool clockwise = false) {
  m.path = {offset, theta_start, theta_end, loops, clockwise};
  m.description.lateral_offset_m = offset;
  m.description.loops = loops;
  out.push_back(std::move(m));
}

/// Paths per scene, clear of the track (>= 1.5 m with the movers' own size) and of the solids.
std::vector<Mover> sceneMovers(const std::string& scene) {
  std::vector<Mover> m;
  const double lap = 2.0 * kPi;
  if (scene == "campus") {
    for (const auto& [a, b] : {std::pair{0.2, 1.2}, {1.9, 2.9}, {3.5, 4.5}, {5.0, 6.0}}) {
      add(m, pedestrian(), 2.5, a, b);
    }
    add(m, pedestrian(), -2.5, 0.8, 1.8);
    add(m, pedestrian(), -2.5, 4.0, 5.0);
    add(m, car(), -9.0, 0.0, lap, true, false);
    add(m, car(), -9.0, 0.0, lap, true, true);
  } else if (scene == "warehouse") {
    for (const auto& [a, b] : {std::pair{0.3, 1.3}, {2.0, 3.0}, {3.8, 4.8}}) {
      add(m, pedestrian(), 1.5, a, b);
    }
    add(m, forklift(), -2.5, 0.0, lap, true, false);
    add(m, forklift(), -2.5, 0.0, lap, true, true);
  } else if (scene == "corridor") {
    add(m, pedestrian(), 0.68, 0.8, 2.35);
    add(m, pedestrian(), 0.68, 3.95, 5.5);
  } else if (scene == "park") {
    for (const auto& [a, b] : {std::pair{1.6, 2.3}, {2.8, 3.5}, {4.2, 4.9}, {5.4, 6.1}}) {
      add(m, pedestrian(), 3.0, a, b);
    }
    // Cars up and down the inner lane of the straights (the corners' inner trees are close).
    for (const auto& [a, b] : {std::pair{1.15, 1.95}, {2.75, 3.55}, {4.35, 5.1}}) {
      add(m, car(), -4.0, a, b);
    }
  }
  return m;
}

/// Speeds (m/s) per kind: drawn uniformly in [lo, hi].
void drawSpeedAndPhase(Mover& m, Random& rng) {
  const bool walker = m.description.kind == "pedestrian";
  const double lo = walker ? 1.1 : m.description.kind == "car" ? 6.0 : 1.8;
  const double hi = walker ? 1.6 : m.description.kind == "car" ? 10.0 : 3.0;
  m.description.speed_m_s = lo + (hi - lo) * rng.uniform();
  m.phase = rng.uniform();
}

void buildArcTable(Mover& m, const TrackRegion& track) {
  std::vector<Eigen::Vector2d> xy(kArcSteps + 1);
  std::vector<double> length(kArcSteps + 1, 0.0);
  for (int i = 0; i <= kArcSteps; ++i) {
    const double theta =
        m.path.theta_start + (m.path.theta_end - m.path.theta_start) * i / kArcSteps;
    xy[i] = pathPoint(track, m.path, theta);
    if (i > 0) length[i] = length[i - 1] + (xy[i] - xy[i - 1]).norm();
  }
  m.length_m = length.back();
  m.arc_xy.resize(kArcSteps + 1);
  int j = 0;  // resample at equal steps of length
  for (int i = 0; i <= kArcSteps; ++i) {
    const double s = m.length_m * i / kArcSteps;
    while (j + 1 < kArcSteps && length[j + 1] < s) ++j;
    const double f = (s - length[j]) / std::max(1e-12, length[j + 1] - length[j]);
    m.arc_xy[i] = xy[j] + std::clamp(f, 0.0, 1.0) * (xy[j + 1] - xy[j]);
  }
}

}  // namespace

std::vector<Mover> makeMovers(const Scene& scene, bool enabled, std::uint64_t seed) {
  if (!enabled) return {};
  std::vector<Mover> movers = sceneMovers(scene.name());
  Random rng(seed, kMoverStream);
  for (Mover& m : movers) {
    drawSpeedAndPhase(m, rng);
    buildArcTable(m, scene.track());
  }
  return movers;
}

void Mover::pose(double t, Eigen::Vector3d& p_world, double& yaw) const {
  // Distance along the path and the direction of travel.
  double s = 0.0;
  bool forward = true;
  const double v = description.speed_m_s;
  if (path.loops) {
    s = std::fmod(phase * length_m + v * t, length_m);
    if (path.clockwise) s = length_m - s;
    forward = !path.clockwise;
  } else {
    const double period = 2.0 * length_m / v;
    const double angle = 2.0 * kPi * (phase + t / period);
    s = 0.5 * length_m * (1.0 - std::cos(angle));
    forward = std::sin(angle) >= 0.0;
  }
  const double x = s / length_m * kArcSteps;
  const int i = std::clamp(static_cast<int>(x), 0, kArcSteps - 1);
  const Eigen::Vector2d a = arc_xy[i], b = arc_xy[i + 1];
  const Eigen::Vector2d xy = a + std::clamp(x - i, 0.0, 1.0) * (b - a);
  p_world = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
  yaw = std::atan2(b.y() - a.y(), b.x() - a.x()) + (forward ? 0.0 : kPi);
}

MoverFrames::MoverFrames(const std::vector<Mover>& movers, double t0, double span_s)
    : movers_(movers), t0_(t0) {
  const int steps = static_cast<int>(std::ceil(span_s / kStep)) + 1;
  p_.resize(static_cast<size_t>(steps) * movers.size());
  R_.resize(p_.size());
  for (int k = 0; k < steps; ++k) {
    for (size_t m = 0; m < movers.size(); ++m) {
      double yaw = 0.0;
      movers[m].pose(t0 + k * kStep, p_[k * movers.size() + m], yaw);
      R_[k * movers.size() + m] =
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
  }
}

std::optional<MoverFrames::Hit> MoverFrames::castRay(const Eigen::Vector3d& origin,
                                                     const Eigen::Vector3d& direction,
                                                     double min_range, double max_range,
                                                     double t) const {
  if (movers_.empty()) return std::nullopt;
  const int steps = static_cast<int>(p_.size() / movers_.size());
  const int k = std::clamp(static_cast<int>(std::lround((t - t0_) / kStep)), 0, steps - 1);
  Hit best;
  best.range = max_range;
  for (size_t m = 0; m < movers_.size(); ++m) {
    const Mover& mover = movers_[m];
    const Eigen::Vector3d& p = p_[k * movers_.size() + m];
    // Bounding sphere first: most rays pass far from every mover.
    const Eigen::Vector3d c = p + Eigen::Vector3d(0, 0, mover.bound_z) - origin;
    const double along = c.dot(direction);
    if (along + mover.bound_radius < min_range || along - mover.bound_radius > best.range) continue;
    if (c.squaredNorm() - along * along > mover.bound_radius * mover.bound_radius) continue;
    const Eigen::Matrix3d& R = R_[k * movers_.size() + m];
    const Eigen::Vector3d o_mover = R.transpose() * (origin - p);
    const Eigen::Vector3d d_mover = R.transpose() * direction;
    for (const Primitive& part : mover.parts) {
      if (auto hit = part.intersect(o_mover, d_mover, min_range, best.range)) {
        best.range = *hit;
        best.mover = static_cast<int>(m);
        best.reflectivity = part.reflectivity;
      }
    }
  }
  if (best.mover < 0) return std::nullopt;
  return best;
}

}  // namespace pointwise_lio::sim
