// Internal representation of IkdTree (not installed; only the ikd_tree*.cpp files include it).
//
// Points live in leaf buckets; internal nodes split on an axis. Nodes and buckets sit in two
// arenas (indices, free lists). Every node keeps the counts and the bounding box of the live
// points of its sub-tree, so that searches and box deletes prune on boxes alone; the split only
// steers where an insert goes, correctness never depends on it (which is what lets voxel
// thinning move a point in place). Deletion is lazy: a whole sub-tree inside a delete box gets
// one tag that is pushed down to the children only when an insert walks through it; a leaf the
// delete reaches drops its deleted points at once. A sub-tree whose balance or deleted fraction
// crosses the alpha thresholds is rebuilt from its live points. See docs/KDTREE.md.
//
// Files: ikd_tree.cpp (public API), ikd_tree_build.cpp (arenas, build, insert, rebuild),
// ikd_tree_delete.cpp (lazy deletion), ikd_tree_thin.cpp (voxel thinning, invariant check),
// ikd_tree_search.cpp (k-nearest search).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "pointwise_lio/core/ikd_tree.hpp"

namespace pointwise_lio::core {
namespace ikd {

constexpr std::int32_t kNone = -1;
constexpr float kInf = std::numeric_limits<float>::infinity();

enum class Overlap { kNone, kSome, kAll };

/// A point as a 4-vector with w = 0, the layout of the node boxes (one SIMD register).
inline Eigen::Vector4f padded(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z(), 0.0f}; }

}  // namespace ikd

struct IkdTree::Impl {
  static constexpr std::uint32_t kBucket = 32;    ///< point slots per leaf
  static constexpr std::size_t kLeafTarget = 16;  ///< build() leaves hold at most this many

  /// The points of one leaf as a structure of arrays, so that the distance loop of a search
  /// vectorises. A deleted slot has x = +inf: its squared distance to any query is +inf, above
  /// every (finite) search bound, so searches need no separate deleted test.
  struct Bucket {
    float x[kBucket];
    float y[kBucket];
    float z[kBucket];
    Eigen::Vector3f point(std::uint32_t j) const { return {x[j], y[j], z[j]}; }
    void set(std::uint32_t j, const Eigen::Vector3f& p) {
      x[j] = p.x();
      y[j] = p.y();
      z[j] = p.z();
    }
    bool deleted(std::uint32_t j) const { return x[j] == ikd::kInf; }
    void erase(std::uint32_t j) { x[j] = ikd::kInf; }
  };

  /// One cache line. The boxes are 4-vectors with w = 0 so that box tests are a few SIMD ops.
  struct alignas(64) Node {
    /// Bounds of the live points of the sub-tree (empty: +inf/-inf).
    Eigen::Vector4f box_min{ikd::kInf, ikd::kInf, ikd::kInf, 0.0f};
    Eigen::Vector4f box_max{-ikd::kInf, -ikd::kInf, -ikd::kInf, 0.0f};
    std::int32_t left = ikd::kNone;  ///< internal node: children (one may be kNone)
    std::int32_t right = ikd::kNone;
    std::int32_t bucket = ikd::kNone;  ///< leaf: its bucket; kNone for internal
    std::uint32_t size = 0;            ///< point slots in the sub-tree, deleted ones included
    std::uint32_t deleted = 0;         ///< deleted slots in the sub-tree
    float split = 0.0f;                ///< internal: inserts with p[axis] < split go left
    std::uint8_t axis = 0;
    bool subtree_deleted = false;  ///< lazy tag (internal): all deleted, children not yet told
    bool leaf() const { return bucket != ikd::kNone; }
    void clearBox() {
      box_min = Eigen::Vector4f(ikd::kInf, ikd::kInf, ikd::kInf, 0.0f);
      box_max = Eigen::Vector4f(-ikd::kInf, -ikd::kInf, -ikd::kInf, 0.0f);
    }
    bool boxEmpty() const { return box_min.x() == ikd::kInf; }
    Eigen::Vector3f lo() const { return box_min.head<3>(); }
    Eigen::Vector3f hi() const { return box_max.head<3>(); }
  };

  IkdTreeConfig config;
  std::vector<Node> nodes;
  std::vector<Bucket> buckets;
  std::vector<std::int32_t> free_nodes, free_buckets;
  std::int32_t root = ikd::kNone;
  std::size_t rebuilds = 0;
  std::vector<Eigen::Vector3f> scratch;  // live points of a sub-tree being rebuilt
  std::vector<std::int32_t> path;        // insert path, root first

  explicit Impl(const IkdTreeConfig& c) : config(c) {}

  std::uint32_t live(std::int32_t i) const {
    return i == ikd::kNone ? 0 : nodes[i].size - nodes[i].deleted;
  }
  std::uint32_t sizeOf(std::int32_t i) const { return i == ikd::kNone ? 0 : nodes[i].size; }
  Bucket& bucketOf(const Node& n) { return buckets[n.bucket]; }
  const Bucket& bucketOf(const Node& n) const { return buckets[n.bucket]; }

  // Arenas, build, insert and rebuild (ikd_tree_build.cpp).
  std::int32_t allocNode(bool reuse);
  std::int32_t allocBucket(bool reuse);
  std::int32_t makeLeaf(const Eigen::Vector3f* first, std::size_t count, bool reuse);
  void release(std::int32_t i);
  void compact();
  void compactIfSparse();
  void pullUp(std::int32_t i);
  std::int32_t buildRange(std::vector<Eigen::Vector3f>& pts, std::size_t lo, std::size_t hi);
  void collectLive(std::int32_t i, std::vector<Eigen::Vector3f>& out) const;
  bool needsRebuild(std::int32_t i) const;
  std::int32_t rebuild(std::int32_t i, const Eigen::Vector3f* extra = nullptr);
  void replaceChild(std::int32_t parent, std::int32_t old_child, std::int32_t new_child);
  void insertPoint(const Eigen::Vector3f& p);

  // Lazy deletion (ikd_tree_delete.cpp).
  void tagDeleted(std::int32_t i);
  void pushDown(std::int32_t i);
  std::int32_t squeezeLeaf(std::int32_t i);
  template <class Classify, class Inside>
  std::int32_t erase(std::int32_t i, const Classify& classify, const Inside& inside,
                     std::size_t& count);
  std::size_t eraseBox(const Box3& box, bool outside);
  /// Deletes every live point whose voxel (edge v) is `key`; `padded_voxel` encloses the voxel.
  std::size_t eraseVoxel(const Box3& padded_voxel, const Eigen::Vector3f& key, float v);

  // Voxel thinning and the invariant check (ikd_tree_thin.cpp).
  template <class Visit>
  void visitBox(std::int32_t i, const Box3& box, const Eigen::Vector4f& lo4,
                const Eigen::Vector4f& hi4, const Visit& visit) const;
  bool insertThinned(const Eigen::Vector3f& p);
  bool movePoint(std::int32_t i, const Eigen::Vector3f& from, const Eigen::Vector3f& to);
  bool consistent(std::int32_t i, std::uint32_t& size, std::uint32_t& dead, Eigen::Vector3f& lo,
                  Eigen::Vector3f& hi, bool tagged) const;

  // k-nearest search (ikd_tree_search.cpp).
  struct KnnQuery;
  static float boxDistance(const Node& n, const Eigen::Vector4f& q);
  void knn(std::int32_t i, KnnQuery& s) const;
  void scanLeaf(const Node& n, KnnQuery& s) const;
};

}  // namespace pointwise_lio::core
