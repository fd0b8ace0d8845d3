// IkdTree: node and bucket arenas, balanced build, single inserts and partial rebuilds.
#include <algorithm>

#include "ikd_tree_impl.hpp"

namespace pointwise_lio::core {

using ikd::kNone;

// Single inserts reuse freed nodes and buckets; rebuilt sub-trees are appended in pre-order
// (cache friendly) and compact() reclaims the holes once they outnumber what is in use.
std::int32_t IkdTree::Impl::allocNode(bool reuse) {
  if (reuse && !free_nodes.empty()) {
    const std::int32_t i = free_nodes.back();
    free_nodes.pop_back();
    nodes[i] = Node{};
    return i;
  }
  nodes.emplace_back();
  return static_cast<std::int32_t>(nodes.size() - 1);
}

std::int32_t IkdTree::Impl::allocBucket(bool reuse) {
  if (reuse && !free_buckets.empty()) {
    const std::int32_t b = free_buckets.back();
    free_buckets.pop_back();
    return b;
  }
  buckets.emplace_back();
  return static_cast<std::int32_t>(buckets.size() - 1);
}

std::int32_t IkdTree::Impl::makeLeaf(const Eigen::Vector3f* first, std::size_t count, bool reuse) {
  const std::int32_t b = allocBucket(reuse);
  const std::int32_t i = allocNode(reuse);
  Node& n = nodes[i];
  n.bucket = b;
  n.size = static_cast<std::uint32_t>(count);
  for (std::size_t j = 0; j < count; ++j) buckets[b].set(static_cast<std::uint32_t>(j), first[j]);
  pullUp(i);
  return i;
}

void IkdTree::Impl::release(std::int32_t i) {
  if (i == kNone) return;
  if (nodes[i].leaf()) {
    free_buckets.push_back(nodes[i].bucket);
  } else {
    release(nodes[i].left);
    release(nodes[i].right);
  }
  free_nodes.push_back(i);
}

// Copies the reachable nodes and buckets in pre-order into fresh arenas; same tree shape.
void IkdTree::Impl::compact() {
  std::vector<Node> packed;
  std::vector<Bucket> packed_buckets;
  packed.reserve(nodes.size() - free_nodes.size());
  packed_buckets.reserve(buckets.size() - free_buckets.size());
  const auto copy = [&](const auto& self, std::int32_t i) -> std::int32_t {
    if (i == kNone) return kNone;
    const auto j = static_cast<std::int32_t>(packed.size());
    packed.push_back(nodes[i]);
    if (nodes[i].leaf()) {
      packed[j].bucket = static_cast<std::int32_t>(packed_buckets.size());
      packed_buckets.push_back(bucketOf(nodes[i]));
      return j;
    }
    const std::int32_t left = self(self, nodes[i].left);
    const std::int32_t right = self(self, nodes[i].right);
    packed[j].left = left;
    packed[j].right = right;
    return j;
  };
  root = copy(copy, root);
  nodes.swap(packed);
  buckets.swap(packed_buckets);
  free_nodes.clear();
  free_buckets.clear();
}

void IkdTree::Impl::compactIfSparse() {
  const bool sparse_nodes = free_nodes.size() > 1024 && free_nodes.size() > nodes.size() / 2;
  const bool sparse_buckets = free_buckets.size() > 256 && free_buckets.size() > buckets.size() / 2;
  if (sparse_nodes || sparse_buckets) compact();
}

// Recompute the counts and the live bounding box of node i from its slots or its children.
void IkdTree::Impl::pullUp(std::int32_t i) {
  Node& n = nodes[i];
  n.clearBox();
  if (n.leaf()) {
    n.deleted = 0;
    const Bucket& b = bucketOf(n);
    for (std::uint32_t j = 0; j < n.size; ++j) {
      if (b.deleted(j)) {
        ++n.deleted;
        continue;
      }
      const Eigen::Vector4f p = ikd::padded(b.point(j));
      n.box_min = n.box_min.cwiseMin(p);
      n.box_max = n.box_max.cwiseMax(p);
    }
    return;
  }
  n.size = sizeOf(n.left) + sizeOf(n.right);
  n.deleted = 0;
  for (std::int32_t c : {n.left, n.right}) {
    if (c == kNone) continue;
    const Node& child = nodes[c];
    n.deleted += child.deleted;
    n.box_min = n.box_min.cwiseMin(child.box_min);
    n.box_max = n.box_max.cwiseMax(child.box_max);
  }
}

// Balanced build of pts[lo, hi): median on the widest axis, leaves of <= kLeafTarget points.
std::int32_t IkdTree::Impl::buildRange(std::vector<Eigen::Vector3f>& pts, std::size_t lo,
                                       std::size_t hi) {
  if (lo >= hi) return kNone;
  if (hi - lo <= kLeafTarget) return makeLeaf(pts.data() + lo, hi - lo, false);
  Eigen::Vector3f mn = pts[lo], mx = pts[lo];
  for (std::size_t j = lo + 1; j < hi; ++j) {
    mn = mn.cwiseMin(pts[j]);
    mx = mx.cwiseMax(pts[j]);
  }
  int axis = 0;
  (mx - mn).maxCoeff(&axis);
  const std::size_t mid = lo + (hi - lo) / 2;
  std::nth_element(
      pts.begin() + lo, pts.begin() + mid, pts.begin() + hi,
      [axis](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a[axis] < b[axis]; });
  const std::int32_t i = allocNode(false);
  nodes[i].axis = static_cast<std::uint8_t>(axis);
  nodes[i].split = pts[mid][axis];
  const std::int32_t left = buildRange(pts, lo, mid);
  const std::int32_t right = buildRange(pts, mid, hi);
  nodes[i].left = left;
  nodes[i].right = right;
  pullUp(i);
  return i;
}

void IkdTree::Impl::collectLive(std::int32_t i, std::vector<Eigen::Vector3f>& out) const {
  if (live(i) == 0) return;  // also stops at lazily tagged sub-trees
  const Node& n = nodes[i];
  if (n.leaf()) {
    const Bucket& b = bucketOf(n);
    for (std::uint32_t j = 0; j < n.size; ++j)
      if (!b.deleted(j)) out.push_back(b.point(j));
    return;
  }
  collectLive(n.left, out);
  collectLive(n.right, out);
}

bool IkdTree::Impl::needsRebuild(std::int32_t i) const {
  const Node& n = nodes[i];
  if (n.leaf() || n.size < config.min_rebuild_size) return false;
  const double larger_child = std::max(sizeOf(n.left), sizeOf(n.right));
  return n.deleted > config.delete_alpha * n.size || larger_child > config.balance_alpha * n.size;
}

// Replaces sub-tree i by a balanced tree of its live points (plus `extra`, if given); returns
// the new root (or kNone).
std::int32_t IkdTree::Impl::rebuild(std::int32_t i, const Eigen::Vector3f* extra) {
  scratch.clear();
  collectLive(i, scratch);
  if (extra) scratch.push_back(*extra);
  release(i);
  if (!extra) ++rebuilds;
  return buildRange(scratch, 0, scratch.size());
}

void IkdTree::Impl::replaceChild(std::int32_t parent, std::int32_t old_child,
                                 std::int32_t new_child) {
  if (parent == kNone) {
    root = new_child;
  } else if (nodes[parent].left == old_child) {
    nodes[parent].left = new_child;
  } else {
    nodes[parent].right = new_child;
  }
}

// Adds p to its leaf (a full leaf is split), then rebuilds the top-most sub-tree on the path
// that crossed a threshold.
void IkdTree::Impl::insertPoint(const Eigen::Vector3f& p) {
  path.clear();
  std::int32_t parent = kNone, i = root;
  while (i != kNone && !nodes[i].leaf()) {
    pushDown(i);
    path.push_back(i);
    parent = i;
    i = p[nodes[i].axis] < nodes[i].split ? nodes[i].left : nodes[i].right;
  }
  if (i == kNone) {
    const std::int32_t leaf = makeLeaf(&p, 1, true);
    if (parent == kNone) {
      root = leaf;
    } else {
      Node& n = nodes[parent];
      (p[n.axis] < n.split ? n.left : n.right) = leaf;
    }
  } else if (nodes[i].size < kBucket) {
    Node& n = nodes[i];
    bucketOf(n).set(n.size++, p);
    pullUp(i);
  } else {  // full leaf: split it (deleted slots are dropped on the way)
    const std::int32_t replacement = rebuild(i, &p);
    replaceChild(parent, i, replacement);
  }
  for (auto it = path.rbegin(); it != path.rend(); ++it) pullUp(*it);
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (!needsRebuild(path[k])) continue;
    replaceChild(k == 0 ? kNone : path[k - 1], path[k], rebuild(path[k]));
    for (std::size_t j = k; j-- > 0;) pullUp(path[j]);
    break;
  }
}

}  // namespace pointwise_lio::core
