// Private to the loop detector: which points of a keyframe lie on structure (walls, trunks,
// poles: surfaces that are not horizontal). Their inlier fraction after ICP verifies a loop; the
// overall overlap alone does not, because the ground (often over half of the points) aligns with
// the ground of any other place.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pointwise_lio::backend {

struct StructureConfig {
  int knn = 8;              ///< neighbours of the normal estimate
  double radius_m = 1.5;    ///< farthest neighbour used
  double max_abs_up = 0.7;  ///< |normal . up| below this: not horizontal (45 deg)
};

/// Per point of `points_level` (gravity-aligned frame, z up): true when its local surface
/// normal is far from vertical.
std::vector<bool> structureMask(const std::vector<Eigen::Vector3f>& points_level,
                                const StructureConfig& config = {});

/// |inliers and structure| / |structure| (0 when there is no structure point).
double structureOverlap(const std::vector<bool>& structure, const std::vector<bool>& inliers,
                        std::size_t* structure_points);

}  // namespace pointwise_lio::backend
