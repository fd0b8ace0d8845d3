// IkdTree: voxel-thinned insert (the voxel keeps the point nearest its centre) and the O(n)
// invariant check used by the tests.
#include "ikd_tree_impl.hpp"

namespace pointwise_lio::core {
namespace {

using ikd::kInf;
using ikd::kNone;

}  // namespace

// Calls visit(point) for every live point inside `box`; prunes on the live boxes, which are
// 4-vectors with w = 0 (as are lo4/hi4 here), so the overlap test is one SIMD compare each way.
template <class Visit>
void IkdTree::Impl::visitBox(std::int32_t i, const Box3& box, const Eigen::Vector4f& lo4,
                             const Eigen::Vector4f& hi4, const Visit& visit) const {
  if (live(i) == 0) return;
  const Node& n = nodes[i];
  if ((n.box_max.array() < lo4.array()).any() || (n.box_min.array() > hi4.array()).any()) return;
  if (n.leaf()) {
    const Bucket& b = bucketOf(n);
    for (std::uint32_t j = 0; j < n.size; ++j) {
      if (b.deleted(j)) continue;
      const Eigen::Vector3f p = b.point(j);
      if (box.contains(p)) visit(p);
    }
    return;
  }
  visitBox(n.left, box, lo4, hi4, visit);
  visitBox(n.right, box, lo4, hi4, visit);
}

// Voxel thinning: the voxel keeps the point nearest its centre. Returns true if p was stored.
bool IkdTree::Impl::insertThinned(const Eigen::Vector3f& p) {
  const float v = static_cast<float>(config.voxel_size_m);
  if (v <= 0.0f) {
    insertPoint(p);
    return true;
  }
  const Eigen::Vector3f key = (p / v).array().floor();
  const Eigen::Vector3f centre = (key.array() + 0.5f) * v;
  // Padded so that rounding at the faces never hides a point; same_voxel decides exactly.
  Box3 voxel;
  voxel.min = centre - Eigen::Vector3f::Constant(0.51f * v);
  voxel.max = centre + Eigen::Vector3f::Constant(0.51f * v);
  const float new_d2 = (p - centre).squaredNorm();
  int occupants = 0;
  float best_d2 = kInf;
  Eigen::Vector3f best = p;
  visitBox(root, voxel, ikd::padded(voxel.min), ikd::padded(voxel.max),
           [&](const Eigen::Vector3f& q) {
             if (Eigen::Vector3f((q / v).array().floor()) != key) return;
             ++occupants;
             const float d2 = (q - centre).squaredNorm();
             if (d2 < best_d2) {
               best_d2 = d2;
               best = q;
             }
           });
  if (best_d2 <= new_d2) return false;
  // The usual case: one worse point in the voxel. Moving it in place keeps the tree's shape
  // (searches prune on the live boxes, which are updated on the way up).
  if (occupants == 1 && movePoint(root, best, p)) return true;
  // Several points (from build(), which does not thin): drop them all.
  if (occupants > 0) eraseVoxel(voxel, key, v);
  insertPoint(p);
  return true;
}

// Replaces the live point `from` by `to` and refreshes the boxes on the path; false if absent.
bool IkdTree::Impl::movePoint(std::int32_t i, const Eigen::Vector3f& from,
                              const Eigen::Vector3f& to) {
  if (live(i) == 0) return false;
  Node& n = nodes[i];
  if ((from.array() < n.lo().array()).any() || (from.array() > n.hi().array()).any()) return false;
  if (n.leaf()) {
    Bucket& b = bucketOf(n);
    std::uint32_t j = 0;
    while (j < n.size && (b.deleted(j) || b.point(j) != from)) ++j;
    if (j == n.size) return false;
    b.set(j, to);
  } else if (!movePoint(n.left, from, to) && !movePoint(n.right, from, to)) {
    return false;
  }
  pullUp(i);
  return true;
}

// Recounts sub-tree i from scratch and compares with its stored counts and live box. Below a
// lazy tag the fields are stale by design and only the structure is counted.
bool IkdTree::Impl::consistent(std::int32_t i, std::uint32_t& size, std::uint32_t& dead,
                               Eigen::Vector3f& lo, Eigen::Vector3f& hi, bool tagged) const {
  size = dead = 0;
  lo.setConstant(kInf);
  hi.setConstant(-kInf);
  if (i == kNone) return true;
  const Node& n = nodes[i];
  if (n.box_min.w() != 0.0f || n.box_max.w() != 0.0f) return false;  // box tests rely on it
  if (n.leaf()) {
    const bool malformed = n.left != kNone || n.right != kNone || n.size > kBucket;
    if (malformed || n.subtree_deleted) return false;
    size = n.size;
    const Bucket& b = bucketOf(n);
    for (std::uint32_t j = 0; j < n.size; ++j) {
      if (tagged || b.deleted(j)) {
        ++dead;
        continue;
      }
      lo = lo.cwiseMin(b.point(j));
      hi = hi.cwiseMax(b.point(j));
    }
  } else {
    const bool below = tagged || n.subtree_deleted;
    std::uint32_t ls, ld, rs, rd;
    Eigen::Vector3f llo, lhi, rlo, rhi;
    if (!consistent(n.left, ls, ld, llo, lhi, below) ||
        !consistent(n.right, rs, rd, rlo, rhi, below))
      return false;
    size = ls + rs;
    dead = ld + rd;
    lo = llo.cwiseMin(rlo);
    hi = lhi.cwiseMax(rhi);
  }
  if (tagged) return true;
  const bool empty = dead == size;
  return n.size == size && n.deleted == dead &&
         (empty ? n.boxEmpty() : (n.lo() == lo && n.hi() == hi));
}

}  // namespace pointwise_lio::core
