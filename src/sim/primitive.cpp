// Exact ray intersection and signed distance of the scene primitives.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pointwise_lio/sim/scene.hpp"

namespace pointwise_lio::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Smallest root of a t^2 + 2 b t + c = 0 in (t_min, t_max), if any.
std::optional<double> nearestQuadraticRoot(double a, double b, double c, double t_min,
                                           double t_max) {
  const double disc = b * b - a * c;
  if (disc < 0.0 || a <= 0.0) return std::nullopt;
  const double sq = std::sqrt(disc);
  for (double t : {(-b - sq) / a, (-b + sq) / a}) {
    if (t > t_min && t < t_max) return t;
  }
  return std::nullopt;
}

/// Slab test in the box frame: entry parameter in (t_min, t_max).
std::optional<double> intersectBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                   const Eigen::Vector3d& half, double t_min, double t_max) {
  double t_enter = -kInf, t_exit = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (std::abs(o[i]) > half[i]) return std::nullopt;
      continue;
    }
    double t0 = (-half[i] - o[i]) / d[i];
    double t1 = (half[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
  }
  if (t_enter > t_exit) return std::nullopt;
  if (t_enter > t_min && t_enter < t_max) return t_enter;
  if (t_enter <= t_min && t_exit > t_min && t_exit < t_max) return t_exit;  // from inside
  return std::nullopt;
}

std::optional<double> intersectCylinder(const Primitive& c, const Eigen::Vector3d& o,
                                        const Eigen::Vector3d& d, double t_min, double t_max) {
  const Eigen::Vector3d rel = o - c.center;
  double best = kInf;
  // Mantle: |rel.xy + t d.xy| = r.
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = rel.x() * d.x() + rel.y() * d.y();
  const double cc = rel.x() * rel.x() + rel.y() * rel.y() - c.radius * c.radius;
  const double disc = b * b - a * cc;
  if (a > 0.0 && disc >= 0.0) {
    const double sq = std::sqrt(disc);
    for (double t : {(-b - sq) / a, (-b + sq) / a}) {
      if (t > t_min && t < t_max && std::abs(rel.z() + t * d.z()) <= c.half_height) {
        best = std::min(best, t);
        break;
      }
    }
  }
  // Caps: z = +-half_height.
  if (std::abs(d.z()) > 1e-300) {
    for (double zc : {-c.half_height, c.half_height}) {
      const double t = (zc - rel.z()) / d.z();
      if (t > t_min && t < std::min(t_max, best)) {
        const double x = rel.x() + t * d.x(), y = rel.y() + t * d.y();
        if (x * x + y * y <= c.radius * c.radius) best = t;
      }
    }
  }
  if (best == kInf) return std::nullopt;
  return best;
}

}  // namespace

Primitive Primitive::plane(const Eigen::Vector3d& normal, double offset, float reflectivity) {
  Primitive p;
  p.type = PrimitiveType::kPlane;
  p.normal = normal.normalized();
  p.offset = offset;
  p.reflectivity = reflectivity;
  return p;
}

Primitive Primitive::box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents,
                         float reflectivity, double yaw, double pitch, double roll) {
  Primitive p;
  p.type = PrimitiveType::kBox;
  p.center = center;
  p.half_extents = half_extents;
  p.R_world_box = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  p.reflectivity = reflectivity;
  return p;
}

Primitive Primitive::boxFromCorners(const Eigen::Vector3d& min_corner,
                                    const Eigen::Vector3d& max_corner, float reflectivity) {
  return box(0.5 * (min_corner + max_corner), 0.5 * (max_corner - min_corner), reflectivity);
}

Primitive Primitive::cylinder(const Eigen::Vector2d& center_xy, double z_min, double z_max,
                              double radius, float reflectivity) {
  Primitive p;
  p.type = PrimitiveType::kCylinder;
  p.center = Eigen::Vector3d(center_xy.x(), center_xy.y(), 0.5 * (z_min + z_max));
  p.half_height = 0.5 * (z_max - z_min);
  p.radius = radius;
  p.reflectivity = reflectivity;
  return p;
}

Primitive Primitive::sphere(const Eigen::Vector3d& center, double radius, float reflectivity) {
  Primitive p;
  p.type = PrimitiveType::kSphere;
  p.center = center;
  p.radius = radius;
  p.reflectivity = reflectivity;
  return p;
}

double Primitive::signedDistance(const Eigen::Vector3d& x) const {
  switch (type) {
    case PrimitiveType::kPlane:
      return normal.dot(x) - offset;
    case PrimitiveType::kBox: {
      const Eigen::Vector3d q = (R_world_box.transpose() * (x - center)).cwiseAbs() - half_extents;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case PrimitiveType::kCylinder: {
      const Eigen::Vector2d q((x - center).head<2>().norm() - radius,
                              std::abs(x.z() - center.z()) - half_height);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case PrimitiveType::kSphere:
      return (x - center).norm() - radius;
  }
  return kInf;
}

std::optional<double> Primitive::intersect(const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& direction, double t_min,
                                           double t_max) const {
  switch (type) {
    case PrimitiveType::kPlane: {
      const double denom = normal.dot(direction);
      if (std::abs(denom) < 1e-300) return std::nullopt;
      const double t = (offset - normal.dot(origin)) / denom;
      if (t > t_min && t < t_max) return t;
      return std::nullopt;
    }
    case PrimitiveType::kBox:
      return intersectBox(R_world_box.transpose() * (origin - center),
                          R_world_box.transpose() * direction, half_extents, t_min, t_max);
    case PrimitiveType::kCylinder:
      return intersectCylinder(*this, origin, direction, t_min, t_max);
    case PrimitiveType::kSphere: {
      const Eigen::Vector3d rel = origin - center;
      return nearestQuadraticRoot(direction.squaredNorm(), rel.dot(direction),
                                  rel.squaredNorm() - radius * radius, t_min, t_max);
    }
  }
  return std::nullopt;
}

double Primitive::exitRange(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                            double t_entry) const {
  if (type == PrimitiveType::kSphere) {
    const Eigen::Vector3d rel = origin - center;
    const double b = rel.dot(direction);
    const double disc = b * b - (rel.squaredNorm() - radius * radius);
    return disc > 0.0 ? std::max(t_entry, -b + std::sqrt(disc)) : t_entry;
  }
  if (type == PrimitiveType::kBox) {
    const Eigen::Vector3d o = R_world_box.transpose() * (origin - center);
    const Eigen::Vector3d d = R_world_box.transpose() * direction;
    double t_exit = kInf;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(d[i]) < 1e-300) continue;
      t_exit = std::min(t_exit, std::max((-half_extents[i] - o[i]) / d[i],
                                         (half_extents[i] - o[i]) / d[i]));
    }
    return std::max(t_entry, t_exit);
  }
  return t_entry;
}

}  // namespace pointwise_lio::sim
