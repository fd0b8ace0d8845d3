// Point-to-plane ICP for loop verification: aligns a source cloud to a target cloud (a few
// keyframes around the loop candidate, in one frame). Gauss-Newton on SE(3) with planes fitted
// to the k nearest target points; returns the fitness, the overlap and the information matrix
// of the result (sum over the inliers at the solution of J^T J / sigma^2, J with respect to the
// right perturbation T (+) [phi, rho] = (R Exp(phi), t + R rho), i.e. in the source frame) so that
// false loops can be rejected.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pointwise_lio/backend/types.hpp"

namespace pointwise_lio::backend {

struct IcpConfig {
  int max_iterations = 30;
  double max_correspondence_m = 1.0;   ///< farther neighbours give no correspondence
  int knn = 5;                         ///< target points per plane fit
  double max_plane_thickness_m = 0.1;  ///< planes thicker than this are not used
  double inlier_distance_m = 0.2;      ///< |point-to-plane| of an inlier after alignment
  double converged_rotation_rad = 1e-4;
  double converged_translation_m = 1e-3;
  double point_sigma_m = 0.05;  ///< residual std for the information matrix
  /// Coarse stage first: correspondences up to this far, Huber threshold a third of it, steps
  /// 10x the converged_* bounds end it; then the fine stage with the values above (m, 0: none).
  /// Widens the basin: 0.5 m / 10 deg initial errors converge in a few coarse iterations.
  double coarse_correspondence_m = 3.0;

  template <class V>
  void visit(V& v) {
    v("max_iterations", max_iterations, "", "ICP iterations at most");
    v("max_correspondence", max_correspondence_m, "m", "farthest ICP correspondence");
    v("knn", knn, "", "target points per plane");
    v("max_plane_thickness", max_plane_thickness_m, "m", "thickest plane used");
    v("inlier_distance", inlier_distance_m, "m", "point-to-plane distance of an inlier");
    v("converged_rotation", converged_rotation_rad, "rad", "ICP stops below this step");
    v("converged_translation", converged_translation_m, "m", "ICP stops below this step");
    v("point_sigma", point_sigma_m, "m", "residual std for the loop edge's information");
    v("coarse_correspondence", coarse_correspondence_m, "m",
      "farthest correspondence of the coarse stage (0: no coarse stage)");
  }
  void validate() const;
};

struct IcpResult {
  bool converged = false;
  int iterations = 0;
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  double fitness_rmse_m = 0.0;  ///< RMSE of the inliers' point-to-plane distances
  double overlap = 0.0;         ///< inliers / source points
  /// Information of T_target_source, [rotation (rad), translation (m)] in the source frame.
  Matrix6d information = Matrix6d::Zero();
  /// Per source point: an inlier at the solution (same order as the source).
  std::vector<bool> inliers;
};

/// Aligns `source` (in its own frame) to `target`, starting at `initial_T_target_source`.
IcpResult alignPointToPlane(const std::vector<Eigen::Vector3f>& source,
                            const std::vector<Eigen::Vector3f>& target,
                            const Eigen::Isometry3d& initial_T_target_source,
                            const IcpConfig& config);

}  // namespace pointwise_lio::backend
