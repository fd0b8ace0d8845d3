// Structure points of a keyframe: the normal of the k nearest neighbours (covariance
// eigenvector of the smallest eigenvalue) is at least 45 deg from vertical.
#include "loop_detector_structure.hpp"

#include <cmath>

#include "pointwise_lio/core/ikd_tree.hpp"
#include "pointwise_lio/core/lidar_update.hpp"

namespace pointwise_lio::backend {
namespace {

bool isStructure(const std::vector<core::Neighbor>& neighbors, double max_abs_up) {
  return std::abs(core::neighborSpread(neighbors).eigenvectors.col(0).z()) < max_abs_up;
}

}  // namespace

std::vector<bool> structureMask(const std::vector<Eigen::Vector3f>& points_level,
                                const StructureConfig& config) {
  std::vector<bool> mask(points_level.size(), false);
  if (points_level.size() < static_cast<std::size_t>(config.knn)) return mask;
  core::IkdTreeConfig tree_config;
  tree_config.voxel_size_m = 0.0;
  core::IkdTree tree(tree_config);
  tree.build(points_level);
  std::vector<core::Neighbor> neighbors;
  for (std::size_t i = 0; i < points_level.size(); ++i) {
    tree.knn(points_level[i], config.knn, static_cast<float>(config.radius_m), neighbors);
    if (static_cast<int>(neighbors.size()) < config.knn) continue;
    mask[i] = isStructure(neighbors, config.max_abs_up);
  }
  return mask;
}

double structureOverlap(const std::vector<bool>& structure, const std::vector<bool>& inliers,
                        std::size_t* structure_points) {
  std::size_t total = 0, matched = 0;
  for (std::size_t i = 0; i < structure.size() && i < inliers.size(); ++i) {
    if (!structure[i]) continue;
    ++total;
    if (inliers[i]) ++matched;
  }
  if (structure_points != nullptr) *structure_points = total;
  return total > 0 ? static_cast<double>(matched) / total : 0.0;
}

}  // namespace pointwise_lio::backend
