// IkdTree: exact k-nearest search with a distance bound.
//
// Depth first, nearer child (by live bounding box) first; a child is entered only if its box is
// within the current bound (the search radius until k points are found, then the k-th squared
// distance). Box tests are 4-wide SIMD on the padded node boxes; a leaf computes the squared
// distances of all its slots in one vectorisable loop (structure-of-arrays bucket, deleted
// slots at +inf) and only then offers the few within the bound.
#include <algorithm>
#include <limits>

#include "ikd_tree_impl.hpp"

namespace pointwise_lio::core {
namespace {

using ikd::kInf;
using ikd::kNone;

}  // namespace

// Squared distance from q (w = 0) to the live box of n (0 inside, +inf for an empty box). The
// per-axis gaps are summed in the same order as a point's squared distance, x + (y + z), which
// is also the order of Eigen's squaredNorm() for a 3-vector. Float rounding being monotone, a
// box distance then never exceeds the computed squared distance of a point inside the box:
// pruning on it can never drop a point that the bound would accept.
float IkdTree::Impl::boxDistance(const Node& n, const Eigen::Vector4f& q) {
  const Eigen::Vector4f gap =
      (n.box_min - q).cwiseMax(q - n.box_max).cwiseMax(Eigen::Vector4f::Zero());
  return gap[0] * gap[0] + (gap[1] * gap[1] + gap[2] * gap[2]);
}

// Results nearest first (ties in the order found); `worst` is the pruning bound: max_d2 until k
// points are found, then the k-th squared distance.
struct IkdTree::Impl::KnnQuery {
  Eigen::Vector4f q;
  std::size_t k;
  float worst;
  std::vector<Neighbor>* out;

  void offer(const Eigen::Vector3f& p, float d2) {
    if (out->size() == k) {
      if (d2 >= worst) return;
      out->pop_back();
    }
    auto at = std::upper_bound(out->begin(), out->end(), d2,
                               [](float d, const Neighbor& nb) { return d < nb.squared_distance; });
    out->insert(at, Neighbor{p, d2});
    if (out->size() == k) worst = out->back().squared_distance;
  }
};

void IkdTree::Impl::scanLeaf(const Node& n, KnnQuery& s) const {
  const Bucket& b = bucketOf(n);
  const float qx = s.q.x(), qy = s.q.y(), qz = s.q.z();
  const std::uint32_t count = n.size;
  float d2[kBucket];
  for (std::uint32_t j = 0; j < count; ++j) {
    const float dx = b.x[j] - qx;
    const float dy = b.y[j] - qy;
    const float dz = b.z[j] - qz;
    d2[j] = dx * dx + (dy * dy + dz * dz);  // Eigen's squaredNorm order, bit for bit
  }
  for (std::uint32_t j = 0; j < count; ++j)
    if (d2[j] <= s.worst) s.offer(b.point(j), d2[j]);
}

// An empty box is infinitely far and the bound is finite, so lazily tagged sub-trees are never
// entered.
void IkdTree::Impl::knn(std::int32_t i, KnnQuery& s) const {
  const Node& n = nodes[i];
  if (n.leaf()) {
    scanLeaf(n, s);
    return;
  }
  std::int32_t near = n.left, far = n.right;
  float near_d2 = near == kNone ? kInf : boxDistance(nodes[near], s.q);
  float far_d2 = far == kNone ? kInf : boxDistance(nodes[far], s.q);
  if (far_d2 < near_d2) {
    std::swap(near, far);
    std::swap(near_d2, far_d2);
  }
  if (near_d2 <= s.worst) knn(near, s);
  if (far_d2 <= s.worst) knn(far, s);
}

void IkdTree::knn(const Eigen::Vector3f& query, int k, float max_distance_m,
                  std::vector<Neighbor>& out) const {
  out.clear();
  const Impl& t = *impl_;
  if (k <= 0 || t.live(t.root) == 0 || !(max_distance_m >= 0.0f) || !query.allFinite()) return;
  // Finite bound (see Impl::knn): an infinite max distance means "any distance".
  const float max_d2 = std::min(max_distance_m * max_distance_m, std::numeric_limits<float>::max());
  const Eigen::Vector4f q = ikd::padded(query);
  if (Impl::boxDistance(t.nodes[t.root], q) > max_d2) return;
  out.reserve(std::min(static_cast<std::size_t>(k), size()));
  Impl::KnnQuery search{q, static_cast<std::size_t>(k), max_d2, &out};
  t.knn(t.root, search);
}

}  // namespace pointwise_lio::core
