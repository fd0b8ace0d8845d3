// Pose graph on SE(3) with Ceres 2.1: one quaternion block (EigenQuaternionManifold) and one
// translation block per node, T_map_enu as one [yaw, tx, ty, tz] block once GPS is aligned.
// The problem is built incrementally (nodes and factors go in as they are added) and solved in
// place by optimize().
#include "pointwise_lio/backend/pose_graph.hpp"

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "pointwise_lio/core/param_check.hpp"
#include "pose_graph_factors.hpp"

namespace pointwise_lio::backend {

namespace {

constexpr double kRobustStageFactor = 4.0;  // Cauchy scale ratio between robust stages

void requirePositive(double value, const char* name) {
  core::requireParam(std::isfinite(value) && value > 0.0, std::string("backend/graph/") + name,
                     value, "a finite value > 0");
}

struct Node {
  double q[4] = {0.0, 0.0, 0.0, 1.0};  // R_map_imu, Eigen order [x, y, z, w]
  double t[3] = {0.0, 0.0, 0.0};       // p_map_imu
};

struct PendingGps {
  int id;
  Eigen::Vector3d p_node_antenna;
  Eigen::Vector3d p_enu;
  Eigen::Matrix3d whitening;
};

/// Upper-triangular U with U^T U = information (r = U e whitens e).
Matrix6d sqrtInformation(const Matrix6d& information) {
  const bool finite = information.allFinite();
  const bool symmetric =
      (information - information.transpose()).norm() <= 1e-9 * (1.0 + information.norm());
  Eigen::LLT<Matrix6d> llt(information);
  if (!finite || !symmetric || llt.info() != Eigen::Success) {
    throw std::invalid_argument("PoseGraph: edge information is not symmetric positive definite");
  }
  return llt.matrixU();
}

bool isFinitePose(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

ceres::Solver::Options solverOptions(int max_iterations) {
  ceres::Solver::Options options;
  options.max_num_iterations = max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  // Sparse Cholesky where Ceres has a sparse library (Debian's: SuiteSparse and Eigen);
  // otherwise conjugate gradients, which still scale to thousands of nodes.
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  } else {
    options.linear_solver_type = ceres::CGNR;
    options.preconditioner_type = ceres::JACOBI;
  }
  return options;
}

}  // namespace

void PoseGraphConfig::validate() const {
  core::requireParam(max_iterations >= 1, "backend/graph/max_iterations", max_iterations,
                     "an integer >= 1");
  requirePositive(loop_robust_scale, "loop_robust_scale");
  requirePositive(odometry_min_rotation_sigma_rad, "odometry_min_rotation_sigma");
  requirePositive(odometry_min_translation_sigma_m, "odometry_min_translation_sigma");
  core::requireParam(std::isfinite(odometry_drift_per_m) && odometry_drift_per_m >= 0.0,
                     "backend/graph/odometry_drift_per_m", odometry_drift_per_m,
                     "a finite value >= 0");
  core::requireParam(std::isfinite(gravity_prior_sigma_rad), "backend/graph/gravity_prior_sigma",
                     gravity_prior_sigma_rad, "a finite value (<= 0 turns the prior off)");
  requirePositive(gps_robust_scale, "gps_robust_scale");
  core::requireParam(loop_robust_stages >= 0 && loop_robust_stages <= 10,
                     "backend/graph/loop_robust_stages", loop_robust_stages,
                     "an integer in [0, 10]");
}

struct PoseGraph::Impl {
  explicit Impl(PoseGraphConfig c) : config(c), problem(problemOptions()) {}

  static ceres::Problem::Options problemOptions() {
    ceres::Problem::Options options;
    // One manifold and loss instance per kind, owned here, shared by the blocks.
    options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return options;
  }

  Node& node(int id) {
    auto it = nodes.find(id);
    if (it == nodes.end()) {
      throw std::invalid_argument("PoseGraph: unknown node " + std::to_string(id));
    }
    return it->second;
  }

  void addRelative(int from, int to, const Eigen::Isometry3d& T_from_to,
                   const Matrix6d& information, ceres::LossFunction* loss) {
    if (from == to) throw std::invalid_argument("PoseGraph: edge from a node to itself");
    if (!isFinitePose(T_from_to)) throw std::invalid_argument("PoseGraph: non-finite edge");
    Node& a = node(from);
    Node& b = node(to);
    problem.AddResidualBlock(
        detail::RelativePoseFunctor::create(T_from_to, sqrtInformation(information)), loss, a.q,
        a.t, b.q, b.t);
  }

  void addGpsResidual(const PendingGps& gps) {
    Node& n = node(gps.id);
    problem.AddResidualBlock(
        detail::GpsFunctor::create(gps.p_node_antenna, gps.p_enu, gps.whitening), &gps_loss, n.q,
        n.t, enu);
    ++gps_in_problem;
  }

  PoseGraphConfig config;
  // Declared before the problem, which refers to them: destroyed after it.
  ceres::EigenQuaternionManifold quaternion_manifold;
  ceres::LossFunctionWrapper loop_loss{new ceres::CauchyLoss(config.loop_robust_scale),
                                       ceres::TAKE_OWNERSHIP};
  ceres::HuberLoss gps_loss{config.gps_robust_scale};
  std::map<int, Node> nodes;  // std::map: the blocks' addresses stay valid as nodes are added
  double enu[4] = {0.0, 0.0, 0.0, 0.0};  // T_map_enu: yaw (rad), translation (m)
  bool has_enu = false;
  std::vector<PendingGps> pending_gps;  // GPS factors waiting for an initial T_map_enu
  std::size_t gps_in_problem = 0;
  std::size_t loop_edges = 0;
  ceres::Problem problem;
};

PoseGraph::PoseGraph(PoseGraphConfig config) {
  config.validate();
  impl_ = std::make_unique<Impl>(config);
}

PoseGraph::~PoseGraph() = default;
PoseGraph::PoseGraph(PoseGraph&&) noexcept = default;
PoseGraph& PoseGraph::operator=(PoseGraph&&) noexcept = default;

void PoseGraph::addNode(int id, const Eigen::Isometry3d& T_map_imu) {
  if (impl_->nodes.count(id)) {
    throw std::invalid_argument("PoseGraph: node " + std::to_string(id) + " added twice");
  }
  if (!isFinitePose(T_map_imu)) throw std::invalid_argument("PoseGraph: non-finite node pose");
  Node& n = impl_->nodes[id];
  const Eigen::Quaterniond q(T_map_imu.rotation());
  Eigen::Map<Eigen::Quaterniond>(n.q) = q.normalized();
  Eigen::Map<Eigen::Vector3d>(n.t) = T_map_imu.translation();
  impl_->problem.AddParameterBlock(n.q, 4, &impl_->quaternion_manifold);
  impl_->problem.AddParameterBlock(n.t, 3);
  if (impl_->nodes.size() == 1) {  // the first node fixes the gauge of the map frame
    impl_->problem.SetParameterBlockConstant(n.q);
    impl_->problem.SetParameterBlockConstant(n.t);
  }
}

void PoseGraph::addOdometryEdge(int from, int to, const Eigen::Isometry3d& T_from_to,
                                const Matrix6d& information) {
  impl_->addRelative(from, to, T_from_to, information, nullptr);
}

void PoseGraph::addLoopEdge(int from, int to, const Eigen::Isometry3d& T_from_to,
                            const Matrix6d& information) {
  impl_->addRelative(from, to, T_from_to, information, &impl_->loop_loss);
  ++impl_->loop_edges;
}

void PoseGraph::addGravityPrior(int id, const Eigen::Vector3d& up_imu) {
  const double sigma = impl_->config.gravity_prior_sigma_rad;
  if (!(up_imu.allFinite() && up_imu.norm() > 1e-9)) {
    throw std::invalid_argument("PoseGraph: gravity prior needs a non-zero finite up vector");
  }
  Node& n = impl_->node(id);
  if (sigma <= 0.0) return;  // prior turned off
  impl_->problem.AddResidualBlock(detail::GravityPriorFunctor::create(up_imu, sigma), nullptr, n.q);
}

void PoseGraph::addGps(int id, const Eigen::Vector3d& p_node_antenna, const Eigen::Vector3d& p_enu,
                       const Eigen::Matrix3d& covariance_enu) {
  impl_->node(id);  // throws on an unknown node
  Eigen::LLT<Eigen::Matrix3d> llt(covariance_enu);
  const bool ok = p_node_antenna.allFinite() && p_enu.allFinite() && covariance_enu.allFinite() &&
                  llt.info() == Eigen::Success;
  if (!ok) throw std::invalid_argument("PoseGraph: GPS fix not finite or covariance not SPD");
  const Eigen::Matrix3d L = llt.matrixL();
  PendingGps gps{id, p_node_antenna, p_enu, L.inverse()};
  if (impl_->has_enu) {
    impl_->addGpsResidual(gps);
  } else {
    impl_->pending_gps.push_back(gps);
  }
}

void PoseGraph::setMapFromEnu(const Eigen::Isometry3d& T_map_enu) {
  if (!isFinitePose(T_map_enu)) throw std::invalid_argument("PoseGraph: non-finite T_map_enu");
  const Eigen::Matrix3d R = T_map_enu.rotation();
  impl_->enu[0] = std::atan2(R(1, 0), R(0, 0));  // the yaw; any tilt is dropped
  Eigen::Map<Eigen::Vector3d>(impl_->enu + 1) = T_map_enu.translation();
  if (impl_->has_enu) return;
  impl_->has_enu = true;
  impl_->problem.AddParameterBlock(impl_->enu, 4);
  for (const PendingGps& gps : impl_->pending_gps) impl_->addGpsResidual(gps);
  impl_->pending_gps.clear();
}

bool PoseGraph::hasMapFromEnu() const { return impl_->has_enu; }

PoseGraphSummary PoseGraph::optimize() {
  PoseGraphSummary out;
  out.gps_factors_used = impl_->gps_in_problem;
  if (impl_->problem.NumResidualBlocks() == 0) {
    out.converged = out.usable = true;
    return out;
  }
  const double scale = impl_->config.loop_robust_scale;
  const auto setLoopScale = [&](double c) {
    impl_->loop_loss.Reset(new ceres::CauchyLoss(c), ceres::TAKE_OWNERSHIP);
  };
  setLoopScale(scale);
  impl_->problem.Evaluate(ceres::Problem::EvaluateOptions(), &out.initial_cost, nullptr, nullptr,
                          nullptr);
  // Graduated non-convexity: the Cauchy loss has a local minimum that leaves a true loop open
  // when its residual starts far out in the tail (large drift). Solve first with a scale
  // kRobustStageFactor^n larger (nearly quadratic), then shrink it stage by stage: true loops
  // close while the loss is still convex for them; false ones are let go as the scale shrinks.
  const int stages = impl_->loop_edges > 0 ? impl_->config.loop_robust_stages : 0;
  const ceres::Solver::Options options = solverOptions(impl_->config.max_iterations);
  ceres::Solver::Summary summary;
  for (int stage = stages; stage >= 0; --stage) {
    setLoopScale(scale * std::pow(kRobustStageFactor, stage));
    ceres::Solve(options, &impl_->problem, &summary);
    out.iterations += static_cast<int>(summary.iterations.size()) - 1;  // [0] is the start
    out.solve_ms += 1e3 * summary.total_time_in_seconds;
    if (!summary.IsSolutionUsable()) break;
  }
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.usable = summary.IsSolutionUsable();
  out.final_cost = summary.final_cost;
  return out;
}

bool PoseGraph::hasNode(int id) const { return impl_->nodes.count(id) > 0; }

Eigen::Isometry3d PoseGraph::pose(int id) const {
  auto it = impl_->nodes.find(id);
  if (it == impl_->nodes.end()) {
    throw std::out_of_range("PoseGraph: unknown node " + std::to_string(id));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Map<const Eigen::Quaterniond>(it->second.q).normalized().toRotationMatrix();
  T.translation() = Eigen::Map<const Eigen::Vector3d>(it->second.t);
  return T;
}

std::vector<int> PoseGraph::nodeIds() const {
  std::vector<int> ids;
  ids.reserve(impl_->nodes.size());
  for (const auto& entry : impl_->nodes) ids.push_back(entry.first);
  return ids;
}

Eigen::Isometry3d PoseGraph::T_map_enu() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(impl_->enu[0], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Map<const Eigen::Vector3d>(impl_->enu + 1);
  return T;
}

std::size_t PoseGraph::loopEdgeCount() const { return impl_->loop_edges; }

std::size_t PoseGraph::gpsFactorCount() const {
  return impl_->gps_in_problem + impl_->pending_gps.size();
}

}  // namespace pointwise_lio::backend
