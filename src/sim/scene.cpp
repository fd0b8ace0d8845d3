// Scene: bounding-volume hierarchy over the bounded primitives (median split on the longest
// axis, two primitives per leaf); planes are unbounded and tested for every ray.
#include "pointwise_lio/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pointwise_lio::sim {
namespace {

constexpr int kLeafSize = 2;

void primitiveBounds(const Primitive& p, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  Eigen::Vector3d half;
  switch (p.type) {
    case PrimitiveType::kBox:
      half = p.R_world_box.cwiseAbs() * p.half_extents;
      break;
    case PrimitiveType::kCylinder:
      half = Eigen::Vector3d(p.radius, p.radius, p.half_height);
      break;
    default:
      half = Eigen::Vector3d::Constant(p.radius);
      break;
  }
  lo = p.center - half;
  hi = p.center + half;
}

/// Ray / axis-aligned box slab test: the entry parameter when the box overlaps
/// (t_min, t_max), otherwise +infinity.
inline double rayEntersBounds(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                              const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir,
                              double t_min, double t_max) {
  const Eigen::Array3d t0 = (lo - origin).array() * inv_dir.array();
  const Eigen::Array3d t1 = (hi - origin).array() * inv_dir.array();
  const double enter = std::max(t_min, t0.min(t1).maxCoeff());
  const double exit = std::min(t_max, t0.max(t1).minCoeff());
  return enter <= exit ? enter : std::numeric_limits<double>::infinity();
}

}  // namespace

Scene::Scene(std::string name, std::vector<Primitive> primitives, TrackRegion track)
    : name_(std::move(name)), primitives_(std::move(primitives)), track_(track) {
  prim_min_.resize(primitives_.size());
  prim_max_.resize(primitives_.size());
  for (size_t i = 0; i < primitives_.size(); ++i) {
    if (primitives_[i].type == PrimitiveType::kPlane) {
      unbounded_.push_back(static_cast<int>(i));
    } else {
      primitiveBounds(primitives_[i], prim_min_[i], prim_max_[i]);
      order_.push_back(static_cast<int>(i));
    }
  }
  if (!order_.empty()) build(0, static_cast<int>(order_.size()));
}

int Scene::build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.box_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  node.box_max = -node.box_min;
  for (int i = first; i < first + count; ++i) {
    node.box_min = node.box_min.cwiseMin(prim_min_[order_[i]]);
    node.box_max = node.box_max.cwiseMax(prim_max_[order_[i]]);
  }
  if (count <= kLeafSize) {
    node.first = first;
    node.count = count;
    nodes_[index] = node;
    return index;
  }
  int axis = 0;
  (node.box_max - node.box_min).maxCoeff(&axis);
  const int mid = first + count / 2;
  auto centre = [&](int i) { return prim_min_[i][axis] + prim_max_[i][axis]; };
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) { return centre(a) < centre(b); });
  node.left = build(first, mid - first);
  node.right = build(mid, first + count - mid);
  nodes_[index] = node;
  return index;
}

std::optional<RayHit> Scene::castRay(const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction, double min_range,
                                     double max_range) const {
  RayHit best;
  best.range = max_range;
  for (int i : unbounded_) {
    if (auto t = primitives_[i].intersect(origin, direction, min_range, best.range)) {
      best.range = *t;
      best.primitive = i;
    }
  }
  if (!nodes_.empty()) {
    const Eigen::Vector3d inv_dir = direction.cwiseInverse();
    traverse(origin, direction, inv_dir, min_range, best);
  }
  if (best.primitive < 0) return std::nullopt;
  return best;
}

void Scene::traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                     const Eigen::Vector3d& inv_direction, double min_range,
                     RayHit& best) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Stack of (node, entry parameter); children are tested at their parent and the nearer one
  // is visited first, so most far nodes are skipped once a hit shortens best.range.
  std::pair<int, double> stack[64];
  int top = 0;
  const double root_enter = rayEntersBounds(nodes_[0].box_min, nodes_[0].box_max, origin,
                                            inv_direction, min_range, best.range);
  if (root_enter == kInf) return;
  stack[top++] = {0, root_enter};
  while (top > 0) {
    const auto [index, enter] = stack[--top];
    if (enter > best.range) continue;
    const Node& node = nodes_[index];
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k) {
        const int i = order_[k];
        if (auto t = primitives_[i].intersect(origin, direction, min_range, best.range)) {
          best.range = *t;
          best.primitive = i;
        }
      }
      continue;
    }
    const Node& l = nodes_[node.left];
    const Node& r = nodes_[node.right];
    const double tl =
        rayEntersBounds(l.box_min, l.box_max, origin, inv_direction, min_range, best.range);
    const double tr =
        rayEntersBounds(r.box_min, r.box_max, origin, inv_direction, min_range, best.range);
    if (top + 2 > 64) continue;  // depth is log2(n): cannot happen for sane scenes
    const bool left_first = tl <= tr;
    const std::pair<int, double> near{left_first ? node.left : node.right, std::min(tl, tr)};
    const std::pair<int, double> far{left_first ? node.right : node.left, std::max(tl, tr)};
    if (far.second != kInf) stack[top++] = far;
    if (near.second != kInf) stack[top++] = near;
  }
}

double Scene::signedDistance(const Eigen::Vector3d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Primitive& prim : primitives_) d = std::min(d, prim.signedDistance(p));
  return d;
}

}  // namespace pointwise_lio::sim
