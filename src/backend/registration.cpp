// Point-to-plane ICP (Chen and Medioni 1992; Gauss-Newton form as in Low 2004), written for this
// project. The target goes into a core::IkdTree (built once, searched read-only).
//
// Per iteration, each source point p (source frame) is moved to q = R p + t; its k nearest target
// points within max_correspondence give a plane (centroid c, normal n = eigenvector of the
// smallest covariance eigenvalue), used when every neighbour is within max_plane_thickness of it
// and the neighbours are not collinear. Residual r = n . (q - c).
//
// Perturbation (right, rotation first, in the SOURCE frame): T <- T (+) [phi, rho] with
//   R <- R Exp(phi),  t <- t + R rho,
// so q(phi, rho) ~ q + R (phi x p) ... = q - R [p]x phi + R rho and, with m = R^T n,
//   dr/dphi = (p x m)^T,  dr/drho = m^T.
// Each Gauss-Newton step solves (sum w J^T J) delta = -(sum w J^T r), Huber weights w with the
// inlier distance as threshold. Stops when |phi| and |rho| fall below the converged_* bounds.
// A coarse stage (correspondences up to coarse_correspondence, Huber at a third of it) runs
// first and widens the basin of convergence; only the fine stage decides `converged`.
// At the solution: inliers = |r| <= inlier_distance, fitness = RMSE of the inliers' r,
// overlap = inliers / source points, information = sum over inliers J^T J / point_sigma^2, in
// the same source-frame [rotation, translation] tangent space (the pose graph's loop edge uses
// the right perturbation of T_match_query as well).
#include "pointwise_lio/backend/registration.hpp"

#include <cmath>

#include "pointwise_lio/core/ikd_tree.hpp"
#include "pointwise_lio/core/lidar_update.hpp"
#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::backend {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Fewest correspondences for a Gauss-Newton step (6 unknowns, with margin).
constexpr int kMinCorrespondences = 12;
/// A plane needs its second-smallest spread at least this multiple of the thickness bound
/// (neighbours on a line give no normal).
constexpr double kMinSpreadOverThickness = 0.5;

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

core::IkdTreeConfig unthinnedTree() {
  core::IkdTreeConfig config;
  config.voxel_size_m = 0.0;  // build() does not thin anyway; the target is used as given
  return config;
}

class PlaneMatcher {
 public:
  PlaneMatcher(const std::vector<Eigen::Vector3f>& target, const IcpConfig& config)
      : config_(config), tree_(unthinnedTree()) {
    tree_.build(target);
  }

  /// The plane near q (target frame) from neighbours within max_distance; false when none.
  bool match(const Eigen::Vector3d& q, double max_distance, std::vector<core::Neighbor>& scratch,
             Plane* plane) const {
    tree_.knn(q.cast<float>(), config_.knn, static_cast<float>(max_distance), scratch);
    if (static_cast<int>(scratch.size()) < std::max(3, config_.knn)) return false;
    return fitPlane(scratch, plane);
  }

 private:
  bool fitPlane(const std::vector<core::Neighbor>& neighbors, Plane* plane) const {
    const core::NeighborSpread spread = core::neighborSpread(neighbors);
    const Eigen::Vector3d& mean = spread.centroid;
    const double variance_1 = spread.eigenvalues(1) / static_cast<double>(neighbors.size());
    const double thickness = config_.max_plane_thickness_m;
    if (std::sqrt(std::max(0.0, variance_1)) < kMinSpreadOverThickness * thickness) {
      return false;
    }
    plane->normal = spread.eigenvectors.col(0);
    plane->centroid = mean;
    for (const auto& nb : neighbors) {
      if (std::abs(plane->normal.dot(nb.point.cast<double>() - mean)) > thickness) return false;
    }
    return true;
  }

  const IcpConfig& config_;
  core::IkdTree tree_;
};

/// One Gauss-Newton stage: correspondence bound, Huber threshold, step bounds, iterations.
struct Stage {
  double max_correspondence_m;
  double huber_m;
  double converged_rotation_rad;
  double converged_translation_m;
  int max_iterations;
};

struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  int count = 0;
};

/// Jacobian of r = n . (R p + t - c) with respect to the right perturbation [phi, rho].
Vector6d residualJacobian(const Eigen::Isometry3d& T, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& normal) {
  const Eigen::Vector3d m = T.linear().transpose() * normal;
  Vector6d J;
  J << p.cross(m), m;
  return J;
}

NormalEquations buildNormalEquations(const std::vector<Eigen::Vector3f>& source,
                                     const Eigen::Isometry3d& T, const PlaneMatcher& matcher,
                                     const Stage& stage) {
  NormalEquations eq;
  std::vector<core::Neighbor> scratch;
  Plane plane;
  for (const Eigen::Vector3f& pf : source) {
    const Eigen::Vector3d p = pf.cast<double>();
    const Eigen::Vector3d q = T * p;
    if (!matcher.match(q, stage.max_correspondence_m, scratch, &plane)) continue;
    const double r = plane.normal.dot(q - plane.centroid);
    const double abs_r = std::abs(r);
    const double w = abs_r <= stage.huber_m ? 1.0 : stage.huber_m / abs_r;
    const Vector6d J = residualJacobian(T, p, plane.normal);
    eq.H.noalias() += w * J * J.transpose();
    eq.g.noalias() += w * r * J;
    ++eq.count;
  }
  return eq;
}

Eigen::Isometry3d boxplus(const Eigen::Isometry3d& T, const Vector6d& delta) {
  Eigen::Isometry3d out = T;
  const Eigen::Vector3d phi = delta.head<3>();
  const double angle = phi.norm();
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();
  if (angle > 1e-12) dR = Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
  out.translation() = T.translation() + T.linear() * delta.tail<3>();
  out.linear() = Eigen::Quaterniond(T.linear() * dR).normalized().toRotationMatrix();
  return out;
}

/// Gauss-Newton step; a tiny damping keeps degenerate directions (a corridor) from exploding.
Vector6d solveStep(const NormalEquations& eq) {
  const double damping = 1e-9 * std::max(1.0, eq.H.trace());
  return (eq.H + damping * Matrix6d::Identity()).ldlt().solve(-eq.g);
}

/// Fitness, overlap and information at the final pose.
void evaluate(const std::vector<Eigen::Vector3f>& source, const PlaneMatcher& matcher,
              const IcpConfig& config, IcpResult* result) {
  std::vector<core::Neighbor> scratch;
  Plane plane;
  double squared_sum = 0.0;
  int inliers = 0;
  result->information.setZero();
  result->inliers.assign(source.size(), false);
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d p = source[i].cast<double>();
    const Eigen::Vector3d q = result->T_target_source * p;
    if (!matcher.match(q, config.max_correspondence_m, scratch, &plane)) continue;
    const double r = plane.normal.dot(q - plane.centroid);
    if (std::abs(r) > config.inlier_distance_m) continue;
    const Vector6d J = residualJacobian(result->T_target_source, p, plane.normal);
    result->information.noalias() += J * J.transpose();
    result->inliers[i] = true;
    squared_sum += r * r;
    ++inliers;
  }
  result->information /= config.point_sigma_m * config.point_sigma_m;
  result->fitness_rmse_m = inliers > 0 ? std::sqrt(squared_sum / inliers) : 0.0;
  result->overlap = source.empty() ? 0.0 : static_cast<double>(inliers) / source.size();
}

/// Gauss-Newton iterations of one stage on result->T_target_source; true when converged.
bool runStage(const std::vector<Eigen::Vector3f>& source, const PlaneMatcher& matcher,
              const Stage& stage, IcpResult* result) {
  for (int it = 0; it < stage.max_iterations; ++it) {
    const NormalEquations eq =
        buildNormalEquations(source, result->T_target_source, matcher, stage);
    ++result->iterations;
    if (eq.count < kMinCorrespondences) return false;
    const Vector6d delta = solveStep(eq);
    if (!delta.allFinite()) return false;
    result->T_target_source = boxplus(result->T_target_source, delta);
    if (delta.head<3>().norm() < stage.converged_rotation_rad &&
        delta.tail<3>().norm() < stage.converged_translation_m) {
      return true;
    }
  }
  return false;
}

}  // namespace

void IcpConfig::validate() const {
  using core::requireParam;
  requireParam(max_iterations >= 1, "backend/loop/icp/max_iterations", max_iterations,
               "an integer >= 1");
  requireParam(std::isfinite(max_correspondence_m) && max_correspondence_m > 0.0,
               "backend/loop/icp/max_correspondence", max_correspondence_m, "a value > 0 m");
  requireParam(knn >= 3 && knn <= 50, "backend/loop/icp/knn", knn, "an integer in [3, 50]");
  requireParam(std::isfinite(max_plane_thickness_m) && max_plane_thickness_m > 0.0,
               "backend/loop/icp/max_plane_thickness", max_plane_thickness_m, "a value > 0 m");
  requireParam(std::isfinite(inlier_distance_m) && inlier_distance_m > 0.0,
               "backend/loop/icp/inlier_distance", inlier_distance_m, "a value > 0 m");
  requireParam(std::isfinite(converged_rotation_rad) && converged_rotation_rad > 0.0,
               "backend/loop/icp/converged_rotation", converged_rotation_rad, "a value > 0 rad");
  requireParam(std::isfinite(converged_translation_m) && converged_translation_m > 0.0,
               "backend/loop/icp/converged_translation", converged_translation_m, "a value > 0 m");
  requireParam(std::isfinite(point_sigma_m) && point_sigma_m > 0.0, "backend/loop/icp/point_sigma",
               point_sigma_m, "a value > 0 m");
  requireParam(std::isfinite(coarse_correspondence_m) && coarse_correspondence_m >= 0.0,
               "backend/loop/icp/coarse_correspondence", coarse_correspondence_m,
               "a value >= 0 m (0: no coarse stage)");
}

IcpResult alignPointToPlane(const std::vector<Eigen::Vector3f>& source,
                            const std::vector<Eigen::Vector3f>& target,
                            const Eigen::Isometry3d& initial_T_target_source,
                            const IcpConfig& config) {
  IcpResult result;
  result.T_target_source = initial_T_target_source;
  if (source.empty() || target.size() < static_cast<std::size_t>(config.knn)) return result;
  const PlaneMatcher matcher(target, config);
  const Stage fine{config.max_correspondence_m, config.inlier_distance_m,
                   config.converged_rotation_rad, config.converged_translation_m,
                   config.max_iterations};
  if (config.coarse_correspondence_m > config.max_correspondence_m) {
    const Stage coarse{config.coarse_correspondence_m, config.coarse_correspondence_m / 3.0,
                       10.0 * config.converged_rotation_rad, 10.0 * config.converged_translation_m,
                       config.max_iterations};
    runStage(source, matcher, coarse, &result);
  }
  result.converged = runStage(source, matcher, fine, &result);
  evaluate(source, matcher, config, &result);
  return result;
}

}  // namespace pointwise_lio::backend
