// Incremental k-d tree, written for this project from the ikd-Tree paper (Cai, Xu, Zhang 2021).
//
// Points live in leaf buckets; internal nodes split on an axis. Nodes and buckets sit in two
// arenas (indices, free lists). Every node keeps the counts and the bounding box of the live
// points of its sub-tree, so that searches and box deletes prune on boxes alone; the split only
// steers where an insert goes, correctness never depends on it (which is what lets voxel
// thinning move a point in place). Deletion is lazy: a whole sub-tree inside a delete box gets
// one tag that is pushed down to the children only when an insert walks through it; a leaf the
// delete reaches drops its deleted points at once. A sub-tree whose balance or deleted fraction
// crosses the alpha thresholds is rebuilt from its live points. See docs/KDTREE.md.
#include "pointwise_lio/core/ikd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::core {
namespace {

constexpr std::int32_t kNone = -1;
constexpr float kInf = std::numeric_limits<float>::infinity();

enum class Overlap { kNone, kSome, kAll };

/// Squared distance from q to the box [lo, hi] (0 inside).
float squaredDistanceToBox(const Eigen::Vector3f& q, const Eigen::Vector3f& lo,
                           const Eigen::Vector3f& hi) {
  return (lo - q).cwiseMax(q - hi).cwiseMax(0.0f).squaredNorm();
}

bool isFinite(const Eigen::Vector3f& p) { return p.allFinite(); }

void requireRange(bool ok, const char* name, double value, const char* expected) {
  if (ok) return;
  std::ostringstream msg;
  msg << "parameter '" << name << "' = " << value << " is invalid: expected " << expected;
  throw ConfigError(msg.str());
}

}  // namespace

void IkdTreeConfig::validate() const {
  requireRange(std::isfinite(voxel_size_m) && voxel_size_m >= 0.0, "map/voxel_size", voxel_size_m,
               "a finite value >= 0 m (0 disables thinning)");
  requireRange(balance_alpha > 0.5 && balance_alpha < 1.0, "map/balance_alpha", balance_alpha,
               "a fraction in (0.5, 1)");
  requireRange(delete_alpha > 0.0 && delete_alpha < 1.0, "map/delete_alpha", delete_alpha,
               "a fraction in (0, 1)");
  requireRange(min_rebuild_size >= 4, "map/min_rebuild_size", static_cast<double>(min_rebuild_size),
               "an integer >= 4");
}

struct IkdTree::Impl {
  static constexpr std::uint32_t kBucket = 32;     ///< point slots per leaf
  static constexpr std::size_t kLeafTarget = 16;  ///< build() leaves hold at most this many

  struct Slot {
    Eigen::Vector3f point;
    bool deleted;
  };
  struct Node {
    /// Bounds of the live points of the sub-tree (empty: +inf/-inf).
    Eigen::Vector3f box_min = Eigen::Vector3f::Constant(kInf);
    Eigen::Vector3f box_max = Eigen::Vector3f::Constant(-kInf);
    std::int32_t left = kNone;    ///< internal node: children (one may be kNone)
    std::int32_t right = kNone;
    std::int32_t bucket = kNone;  ///< leaf: first of its kBucket slots; kNone for internal
    std::uint32_t size = 0;       ///< point slots in the sub-tree, deleted ones included
    std::uint32_t deleted = 0;    ///< deleted slots in the sub-tree
    float split = 0.0f;           ///< internal: inserts with p[axis] < split go left
    std::uint8_t axis = 0;
    bool subtree_deleted = false;  ///< lazy tag (internal): all deleted, children not yet told
    bool leaf() const { return bucket != kNone; }
  };

  IkdTreeConfig config;
  std::vector<Node> nodes;
  std::vector<Slot> slots;  // leaf buckets, kBucket consecutive slots each
  std::vector<std::int32_t> free_nodes, free_buckets;
  std::int32_t root = kNone;
  std::size_t rebuilds = 0;
  std::vector<Eigen::Vector3f> scratch;  // live points of a sub-tree being rebuilt
  std::vector<std::int32_t> path;        // insert path, root first

  explicit Impl(const IkdTreeConfig& c) : config(c) {}

  std::uint32_t live(std::int32_t i) const {
    return i == kNone ? 0 : nodes[i].size - nodes[i].deleted;
  }
  std::uint32_t sizeOf(std::int32_t i) const { return i == kNone ? 0 : nodes[i].size; }
  Slot* bucketOf(const Node& n) { return slots.data() + n.bucket; }
  const Slot* bucketOf(const Node& n) const { return slots.data() + n.bucket; }

  // Single inserts reuse freed nodes and buckets; rebuilt sub-trees are appended in pre-order
  // (cache friendly) and compact() reclaims the holes once they outnumber what is in use.
  std::int32_t allocNode(bool reuse) {
    if (reuse && !free_nodes.empty()) {
      const std::int32_t i = free_nodes.back();
      free_nodes.pop_back();
      nodes[i] = Node{};
      return i;
    }
    nodes.emplace_back();
    return static_cast<std::int32_t>(nodes.size() - 1);
  }
  std::int32_t allocBucket(bool reuse) {
    if (reuse && !free_buckets.empty()) {
      const std::int32_t b = free_buckets.back();
      free_buckets.pop_back();
      return b;
    }
    slots.resize(slots.size() + kBucket);
    return static_cast<std::int32_t>(slots.size() - kBucket);
  }

  std::int32_t makeLeaf(const Eigen::Vector3f* first, std::size_t count, bool reuse) {
    const std::int32_t b = allocBucket(reuse);
    const std::int32_t i = allocNode(reuse);
    Node& n = nodes[i];
    n.bucket = b;
    n.size = static_cast<std::uint32_t>(count);
    for (std::size_t j = 0; j < count; ++j) slots[b + j] = Slot{first[j], false};
    pullUp(i);
    return i;
  }

  void release(std::int32_t i) {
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
  void compact() {
    std::vector<Node> packed;
    std::vector<Slot> packed_slots;
    packed.reserve(nodes.size() - free_nodes.size());
    packed_slots.reserve(slots.size() - free_buckets.size() * kBucket);
    const auto copy = [&](const auto& self, std::int32_t i) -> std::int32_t {
      if (i == kNone) return kNone;
      const auto j = static_cast<std::int32_t>(packed.size());
      packed.push_back(nodes[i]);
      if (nodes[i].leaf()) {
        packed[j].bucket = static_cast<std::int32_t>(packed_slots.size());
        const Slot* b = bucketOf(nodes[i]);
        packed_slots.insert(packed_slots.end(), b, b + kBucket);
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
    slots.swap(packed_slots);
    free_nodes.clear();
    free_buckets.clear();
  }

  void compactIfSparse() {
    const bool sparse_nodes = free_nodes.size() > 1024 && free_nodes.size() > nodes.size() / 2;
    const std::size_t buckets = slots.size() / kBucket;
    const bool sparse_buckets = free_buckets.size() > 256 && free_buckets.size() > buckets / 2;
    if (sparse_nodes || sparse_buckets) compact();
  }

  // Recompute the counts and the live bounding box of node i from its slots or its children.
  void pullUp(std::int32_t i) {
    Node& n = nodes[i];
    n.box_min.setConstant(kInf);
    n.box_max.setConstant(-kInf);
    if (n.leaf()) {
      n.deleted = 0;
      const Slot* b = bucketOf(n);
      for (std::uint32_t j = 0; j < n.size; ++j) {
        if (b[j].deleted) {
          ++n.deleted;
          continue;
        }
        n.box_min = n.box_min.cwiseMin(b[j].point);
        n.box_max = n.box_max.cwiseMax(b[j].point);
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

  void tagDeleted(std::int32_t i) {
    Node& n = nodes[i];
    if (n.leaf()) {
      Slot* b = bucketOf(n);
      for (std::uint32_t j = 0; j < n.size; ++j) b[j].deleted = true;
    } else {
      n.subtree_deleted = true;
    }
    n.deleted = n.size;
    n.box_min.setConstant(kInf);
    n.box_max.setConstant(-kInf);
  }

  void pushDown(std::int32_t i) {
    Node& n = nodes[i];
    if (!n.subtree_deleted) return;
    n.subtree_deleted = false;
    if (n.left != kNone) tagDeleted(n.left);
    if (n.right != kNone) tagDeleted(n.right);
  }

  // Balanced build of pts[lo, hi): median on the widest axis, leaves of <= kLeafTarget points.
  std::int32_t buildRange(std::vector<Eigen::Vector3f>& pts, std::size_t lo, std::size_t hi) {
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
    std::nth_element(pts.begin() + lo, pts.begin() + mid, pts.begin() + hi,
                     [axis](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
                       return a[axis] < b[axis];
                     });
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

  void collectLive(std::int32_t i, std::vector<Eigen::Vector3f>& out) const {
    if (live(i) == 0) return;  // also stops at lazily tagged sub-trees
    const Node& n = nodes[i];
    if (n.leaf()) {
      const Slot* b = bucketOf(n);
      for (std::uint32_t j = 0; j < n.size; ++j)
        if (!b[j].deleted) out.push_back(b[j].point);
      return;
    }
    collectLive(n.left, out);
    collectLive(n.right, out);
  }

  bool needsRebuild(std::int32_t i) const {
    const Node& n = nodes[i];
    if (n.leaf() || n.size < config.min_rebuild_size) return false;
    const double larger_child = std::max(sizeOf(n.left), sizeOf(n.right));
    return n.deleted > config.delete_alpha * n.size || larger_child > config.balance_alpha * n.size;
  }

  // Replaces sub-tree i by a balanced tree of its live points (plus `extra`, if given); returns
  // the new root (or kNone).
  std::int32_t rebuild(std::int32_t i, const Eigen::Vector3f* extra = nullptr) {
    scratch.clear();
    collectLive(i, scratch);
    if (extra) scratch.push_back(*extra);
    release(i);
    if (!extra) ++rebuilds;
    return buildRange(scratch, 0, scratch.size());
  }

  std::int32_t& childLink(std::int32_t parent, const Eigen::Vector3f& p) {
    if (parent == kNone) return root;
    Node& n = nodes[parent];
    return p[n.axis] < n.split ? n.left : n.right;
  }

  void replaceChild(std::int32_t parent, std::int32_t old_child, std::int32_t new_child) {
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
  void insertPoint(const Eigen::Vector3f& p) {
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
      childLink(parent, p) = leaf;
    } else if (nodes[i].size < kBucket) {
      Node& n = nodes[i];
      bucketOf(n)[n.size++] = Slot{p, false};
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

  // Drops the deleted slots of a leaf; releases it when none is left. Returns its index or kNone.
  std::int32_t squeezeLeaf(std::int32_t i) {
    Node& n = nodes[i];
    Slot* b = bucketOf(n);
    std::uint32_t kept = 0;
    for (std::uint32_t j = 0; j < n.size; ++j)
      if (!b[j].deleted) b[kept++] = b[j];
    n.size = kept;
    n.deleted = 0;
    if (kept > 0) return i;
    release(i);
    return kNone;
  }

  // Lazily deletes the live points for which `inside` holds; `classify` tells from a sub-tree's
  // live box whether none, some or all of it can be inside. Returns the (possibly rebuilt) root.
  template <class Classify, class Inside>
  std::int32_t erase(std::int32_t i, const Classify& classify, const Inside& inside,
                     std::size_t& count) {
    if (live(i) == 0) return i;
    const Overlap overlap = classify(nodes[i].box_min, nodes[i].box_max);
    if (overlap == Overlap::kNone) return i;
    if (overlap == Overlap::kAll) {  // a tagged node keeps its counts: no pullUp from children
      count += live(i);
      tagDeleted(i);
      if (nodes[i].leaf()) return squeezeLeaf(i);
      return needsRebuild(i) ? rebuild(i) : i;
    }
    if (nodes[i].leaf()) {
      Slot* b = bucketOf(nodes[i]);
      for (std::uint32_t j = 0; j < nodes[i].size; ++j) {
        if (b[j].deleted || !inside(b[j].point)) continue;
        b[j].deleted = true;
        ++count;
      }
    } else {
      const std::int32_t left = erase(nodes[i].left, classify, inside, count);
      nodes[i].left = left;
      const std::int32_t right = erase(nodes[i].right, classify, inside, count);
      nodes[i].right = right;
    }
    if (nodes[i].leaf()) {
      i = squeezeLeaf(i);
      if (i != kNone) pullUp(i);
      return i;
    }
    pullUp(i);
    if (nodes[i].size == 0) {
      release(i);
      return kNone;
    }
    return needsRebuild(i) ? rebuild(i) : i;
  }

  template <class Visit>
  void visitBox(std::int32_t i, const Box3& box, const Visit& visit) const {
    if (live(i) == 0) return;
    const Node& n = nodes[i];
    if ((n.box_max.array() < box.min.array()).any() || (n.box_min.array() > box.max.array()).any())
      return;
    if (n.leaf()) {
      const Slot* b = bucketOf(n);
      for (std::uint32_t j = 0; j < n.size; ++j)
        if (!b[j].deleted && box.contains(b[j].point)) visit(b[j].point);
      return;
    }
    visitBox(n.left, box, visit);
    visitBox(n.right, box, visit);
  }

  // Voxel thinning: the voxel keeps the point nearest its centre. Returns true if p was stored.
  bool insertThinned(const Eigen::Vector3f& p) {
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
    const auto same_voxel = [&](const Eigen::Vector3f& q) {
      return Eigen::Vector3f((q / v).array().floor()) == key;
    };
    const float new_d2 = (p - centre).squaredNorm();
    int occupants = 0;
    float best_d2 = kInf;
    Eigen::Vector3f best = p;
    visitBox(root, voxel, [&](const Eigen::Vector3f& q) {
      if (!same_voxel(q)) return;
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
    if (occupants > 0) {  // several points (from build(), which does not thin): drop them all
      const auto classify = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
        const bool apart = (hi.array() < voxel.min.array()).any() ||
                           (lo.array() > voxel.max.array()).any();
        return apart ? Overlap::kNone : Overlap::kSome;
      };
      std::size_t removed = 0;
      root = erase(root, classify, same_voxel, removed);
    }
    insertPoint(p);
    return true;
  }

  // Replaces the live point `from` by `to` and refreshes the boxes on the path; false if absent.
  bool movePoint(std::int32_t i, const Eigen::Vector3f& from, const Eigen::Vector3f& to) {
    if (live(i) == 0) return false;
    Node& n = nodes[i];
    if ((from.array() < n.box_min.array()).any() || (from.array() > n.box_max.array()).any())
      return false;
    if (n.leaf()) {
      Slot* b = bucketOf(n);
      std::uint32_t j = 0;
      while (j < n.size && (b[j].deleted || b[j].point != from)) ++j;
      if (j == n.size) return false;
      b[j].point = to;
    } else if (!movePoint(n.left, from, to) && !movePoint(n.right, from, to)) {
      return false;
    }
    pullUp(i);
    return true;
  }

  // Recounts sub-tree i from scratch and compares with its stored counts and live box. Below a
  // lazy tag the fields are stale by design and only the structure is counted.
  bool consistent(std::int32_t i, std::uint32_t& size, std::uint32_t& dead, Eigen::Vector3f& lo,
                  Eigen::Vector3f& hi, bool tagged) const {
    size = dead = 0;
    lo.setConstant(kInf);
    hi.setConstant(-kInf);
    if (i == kNone) return true;
    const Node& n = nodes[i];
    if (n.leaf()) {
      const bool malformed = n.left != kNone || n.right != kNone || n.size > kBucket;
      if (malformed || n.subtree_deleted) return false;
      size = n.size;
      const Slot* b = bucketOf(n);
      for (std::uint32_t j = 0; j < n.size; ++j) {
        if (tagged || b[j].deleted) {
          ++dead;
          continue;
        }
        lo = lo.cwiseMin(b[j].point);
        hi = hi.cwiseMax(b[j].point);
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
           (empty ? n.box_min.x() == kInf : (n.box_min == lo && n.box_max == hi));
  }

  // k-nearest search state: results nearest first; `worst` is the pruning bound, max_d2 until
  // k points are found, then the k-th squared distance.
  struct KnnQuery {
    Eigen::Vector3f q;
    std::size_t k;
    float worst;
    std::vector<Neighbor>* out;

    void offer(const Eigen::Vector3f& p, float d2) {
      if (out->size() == k) {
        if (d2 >= worst) return;
        out->pop_back();
      }
      auto at = std::upper_bound(out->begin(), out->end(), d2, [](float d, const Neighbor& nb) {
        return d < nb.squared_distance;
      });
      out->insert(at, Neighbor{p, d2});
      if (out->size() == k) worst = out->back().squared_distance;
    }
  };

  float boxDistance(std::int32_t c, const Eigen::Vector3f& q) const {
    return c == kNone ? kInf : squaredDistanceToBox(q, nodes[c].box_min, nodes[c].box_max);
  }

  // Scans a leaf, or visits the nearer child (by live bounding box) first; an empty box is
  // infinitely far and the bound is finite, so lazily tagged sub-trees are never entered.
  void knn(std::int32_t i, KnnQuery& s) const {
    const Node& n = nodes[i];
    if (n.leaf()) {
      const Slot* b = bucketOf(n);
      for (std::uint32_t j = 0; j < n.size; ++j) {
        const float d2 = (b[j].point - s.q).squaredNorm();
        if (d2 <= s.worst && !b[j].deleted) s.offer(b[j].point, d2);
      }
      return;
    }
    std::int32_t near = n.left, far = n.right;
    float near_d2 = boxDistance(near, s.q), far_d2 = boxDistance(far, s.q);
    if (far_d2 < near_d2) {
      std::swap(near, far);
      std::swap(near_d2, far_d2);
    }
    if (near_d2 <= s.worst) knn(near, s);
    if (far_d2 <= s.worst) knn(far, s);
  }
};

IkdTree::IkdTree(IkdTreeConfig config) : impl_(std::make_unique<Impl>(config)) {
  config.validate();
}
IkdTree::~IkdTree() = default;
IkdTree::IkdTree(IkdTree&&) noexcept = default;
IkdTree& IkdTree::operator=(IkdTree&&) noexcept = default;

void IkdTree::build(const std::vector<Eigen::Vector3f>& points) {
  clear();
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(points.size());
  for (const auto& p : points)
    if (isFinite(p)) pts.push_back(p);
  impl_->nodes.reserve(pts.size() / 3 + 1);
  impl_->slots.reserve((pts.size() / Impl::kLeafTarget + 1) * Impl::kBucket * 2);
  impl_->root = impl_->buildRange(pts, 0, pts.size());
}

std::size_t IkdTree::insert(const std::vector<Eigen::Vector3f>& points) {
  std::size_t added = 0;
  for (const auto& p : points)
    if (isFinite(p) && impl_->insertThinned(p)) ++added;
  impl_->compactIfSparse();
  return added;
}

std::size_t IkdTree::deleteBox(const Box3& box) {
  const auto classify = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    if ((hi.array() < box.min.array()).any() || (lo.array() > box.max.array()).any())
      return Overlap::kNone;
    if ((lo.array() >= box.min.array()).all() && (hi.array() <= box.max.array()).all())
      return Overlap::kAll;
    return Overlap::kSome;
  };
  const auto inside = [&](const Eigen::Vector3f& p) { return box.contains(p); };
  std::size_t count = 0;
  impl_->root = impl_->erase(impl_->root, classify, inside, count);
  impl_->compactIfSparse();
  return count;
}

std::size_t IkdTree::deleteOutside(const Box3& box) {
  const auto classify = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    if ((lo.array() >= box.min.array()).all() && (hi.array() <= box.max.array()).all())
      return Overlap::kNone;
    if ((hi.array() < box.min.array()).any() || (lo.array() > box.max.array()).any())
      return Overlap::kAll;
    return Overlap::kSome;
  };
  const auto outside = [&](const Eigen::Vector3f& p) { return !box.contains(p); };
  std::size_t count = 0;
  impl_->root = impl_->erase(impl_->root, classify, outside, count);
  impl_->compactIfSparse();
  return count;
}

void IkdTree::knn(const Eigen::Vector3f& query, int k, float max_distance_m,
                  std::vector<Neighbor>& out) const {
  out.clear();
  if (k <= 0 || impl_->live(impl_->root) == 0 || !(max_distance_m >= 0.0f)) return;
  // Finite bound (see Impl::knn): an infinite max distance means "any distance".
  const float max_d2 =
      std::min(max_distance_m * max_distance_m, std::numeric_limits<float>::max());
  if (impl_->boxDistance(impl_->root, query) > max_d2) return;
  out.reserve(std::min(static_cast<std::size_t>(k), size()));
  Impl::KnnQuery search{query, static_cast<std::size_t>(k), max_d2, &out};
  impl_->knn(impl_->root, search);
}

std::size_t IkdTree::size() const { return impl_->live(impl_->root); }
std::size_t IkdTree::nodeCount() const { return impl_->sizeOf(impl_->root); }
std::size_t IkdTree::rebuildCount() const { return impl_->rebuilds; }
std::size_t IkdTree::memoryBytes() const {
  const Impl& m = *impl_;
  return sizeof(Impl) + m.nodes.capacity() * sizeof(Impl::Node) +
         m.slots.capacity() * sizeof(Impl::Slot) +
         (m.free_nodes.capacity() + m.free_buckets.capacity() + m.path.capacity()) *
             sizeof(std::int32_t) +
         m.scratch.capacity() * sizeof(Eigen::Vector3f);
}

bool IkdTree::checkInvariants() const {
  std::uint32_t size, dead;
  Eigen::Vector3f lo, hi;
  return impl_->consistent(impl_->root, size, dead, lo, hi, false);
}

std::vector<Eigen::Vector3f> IkdTree::points() const {
  std::vector<Eigen::Vector3f> out;
  out.reserve(size());
  impl_->collectLive(impl_->root, out);
  return out;
}

void IkdTree::clear() {
  impl_->nodes = {};
  impl_->slots = {};
  impl_->free_nodes = {};
  impl_->free_buckets = {};
  impl_->scratch = {};
  impl_->root = kNone;
}

const IkdTreeConfig& IkdTree::config() const { return impl_->config; }

}  // namespace pointwise_lio::core
