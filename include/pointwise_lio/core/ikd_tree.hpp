// Incremental k-d tree for the LiDAR map (written for this project from the ikd-Tree paper,
// Cai et al. 2021): insert with voxel thinning, box delete, k-nearest search with a distance
// bound, lazy deletion and re-balancing of unbalanced sub-trees by partial rebuilds.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace pointwise_lio::core {

struct IkdTreeConfig {
  /// Voxel edge for thinning on insert (m). A new point is dropped when the voxel that contains
  /// it already holds a point closer to the voxel centre. 0 disables thinning.
  double voxel_size_m = 0.5;
  /// A sub-tree is rebuilt when a child holds more than this fraction of its nodes (0.5..1).
  double balance_alpha = 0.7;
  /// A sub-tree is rebuilt when more than this fraction of its nodes is deleted (0..1).
  double delete_alpha = 0.5;
  /// Sub-trees smaller than this are never rebuilt.
  std::size_t min_rebuild_size = 32;
  /// Validate the fields; throws std::invalid_argument naming the parameter.
  void validate() const;
};

/// Axis-aligned box, inclusive bounds (m).
struct Box3 {
  Eigen::Vector3f min = Eigen::Vector3f::Zero();
  Eigen::Vector3f max = Eigen::Vector3f::Zero();
  bool contains(const Eigen::Vector3f& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

struct Neighbor {
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
  float squared_distance = 0.0f;  ///< m^2
};

class IkdTree {
 public:
  explicit IkdTree(IkdTreeConfig config = {});
  ~IkdTree();
  IkdTree(const IkdTree&) = delete;
  IkdTree& operator=(const IkdTree&) = delete;
  IkdTree(IkdTree&&) noexcept;
  IkdTree& operator=(IkdTree&&) noexcept;

  /// Replaces the content with a balanced tree of `points` (no thinning).
  void build(const std::vector<Eigen::Vector3f>& points);
  /// Inserts points with voxel thinning; returns how many were stored (a point that replaces a
  /// worse one in its voxel counts; a dropped or non-finite point does not).
  std::size_t insert(const std::vector<Eigen::Vector3f>& points);
  /// Lazily deletes every point inside `box`; returns how many were deleted.
  std::size_t deleteBox(const Box3& box);
  /// Deletes every point outside `box` (the local-map window); returns how many.
  std::size_t deleteOutside(const Box3& box);
  /// Up to k nearest live points with squared distance <= max_distance_m^2, nearest first.
  /// Const and stateless: any number of threads may search at once (not during a mutation).
  void knn(const Eigen::Vector3f& query, int k, float max_distance_m,
           std::vector<Neighbor>& out) const;

  std::size_t size() const;           ///< live points
  std::size_t nodeCount() const;      ///< stored points incl. lazily deleted ones not yet removed
  std::size_t rebuildCount() const;   ///< partial rebuilds done so far
  std::size_t memoryBytes() const;    ///< heap held by the tree (node arena and scratch)
  std::vector<Eigen::Vector3f> points() const;  ///< all live points
  /// Test aid, O(n): recounts every sub-tree and checks the stored counts and live boxes.
  bool checkInvariants() const;
  void clear();
  const IkdTreeConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pointwise_lio::core
