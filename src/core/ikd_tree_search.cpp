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

// Results nearest first (ties in the order found) in a caller-sized array of k slots, kept
// sorted by insertion from the back (k is small); `worst` is the pruning bound: max_d2 until k
// points are found, then the k-th squared distance.
struct IkdTree::Impl::KnnQuery {
  Eigen::Vector4f q;
  std::size_t k;
  float worst;
  Neighbor* found;
  std::size_t count = 0;

  void offer(const Eigen::Vector3f& p, float d2) {
    std::size_t at = count;
    if (count == k) {
      if (d2 >= worst) return;
      at = k - 1;  // the current k-th drops out
    } else {
      ++count;
    }
    for (; at > 0 && found[at - 1].squared_distance > d2; --at) found[at] = found[at - 1];
    found[at] = Neighbor{p, d2};
    if (count == k) worst = found[k - 1].squared_distance;
  }
};

void IkdTree::Impl::scanLeaf(const Node& n, KnnQuery& s) const {
  const Bucket& b = bucketOf(n);
  const float qx = s.q.x(), qy = s.q.y(), qz = s.q.z();
  const std::uint32_t count = n.size;
  // Blocks of 8 slots (two SIMD registers), so the loop has no scalar tail; slots past `count`
  // hold stale finite values or +inf, never read by the offer loop below.
  static_assert(kBucket % 8 == 0, "bucket size must be a multiple of the block");
  float d2[kBucket];
  for (std::uint32_t block = 0; block < count; block += 8) {
    for (std::uint32_t j = block; j < block + 8; ++j) {
      const float dx = b.x[j] - qx;
      const float dy = b.y[j] - qy;
      const float dz = b.z[j] - qz;
      d2[j] = dx * dx + (dy * dy + dz * dz);  // Eigen's squaredNorm order, bit for bit
    }
  }
  // The slots within the bound as a bit mask (branch-free), then only those are offered, each
  // checked again against the bound as it shrinks.
  static_assert(kBucket <= 32, "the candidate mask is 32 bits");
  std::uint32_t candidates = 0;
  const float bound = s.worst;
  for (std::uint32_t j = 0; j < count; ++j)
    candidates |= static_cast<std::uint32_t>(d2[j] <= bound) << j;
  while (candidates != 0) {
    const auto j = static_cast<std::uint32_t>(__builtin_ctz(candidates));
    candidates &= candidates - 1;
    if (d2[j] <= s.worst) s.offer(b.point(j), d2[j]);
  }
}

// An empty box is infinitely far and the bound is finite, so lazily tagged sub-trees are never
// entered.
void IkdTree::Impl::knn(std::int32_t i, KnnQuery& s) const {
  const Node& n = nodes[i];
  if (n.leaf()) {
    scanLeaf(n, s);
    return;
  }
  // Nearer child first (the left one on a tie), chosen with selects: which side is nearer is
  // a coin toss for the branch predictor.
  const float left_d2 = n.left == kNone ? kInf : boxDistance(nodes[n.left], s.q);
  const float right_d2 = n.right == kNone ? kInf : boxDistance(nodes[n.right], s.q);
  const bool right_first = right_d2 < left_d2;
  const std::int32_t near = right_first ? n.right : n.left;
  const std::int32_t far = right_first ? n.left : n.right;
  const float near_d2 = right_first ? right_d2 : left_d2;
  const float far_d2 = right_first ? left_d2 : right_d2;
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
  // More than the live points can never be found: no need for more slots.
  out.resize(std::min(static_cast<std::size_t>(k), size()));
  Impl::KnnQuery search{q, out.size(), max_d2, out.data()};
  t.knn(t.root, search);
  out.resize(search.count);
}

}  // namespace pointwise_lio::core
