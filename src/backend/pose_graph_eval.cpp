// Evaluates single pose-graph factors through Ceres (for the Jacobian tests).
#include "pose_graph_eval.hpp"

#include <ceres/manifold.h>

#include <Eigen/Cholesky>
#include <memory>

#include "pose_graph_factors.hpp"

namespace pointwise_lio::backend::detail {

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Block {
  std::vector<double> values;
  bool quaternion;
};

Block quaternionBlock(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(T.rotation()).normalized();
  return {{q.x(), q.y(), q.z(), q.w()}, true};
}

Block vectorBlock(const Eigen::VectorXd& v) {
  return {std::vector<double>(v.data(), v.data() + v.size()), false};
}

FactorEvaluation evaluate(const ceres::CostFunction& cost, const std::vector<Block>& blocks) {
  const int m = cost.num_residuals();
  FactorEvaluation out;
  out.residual.resize(m);
  std::vector<const double*> parameters;
  std::vector<RowMajorMatrix> jacobians;  // Ceres writes row-major Jacobians
  std::vector<double*> jacobian_ptrs;
  for (const Block& b : blocks) {
    parameters.push_back(b.values.data());
    jacobians.emplace_back(m, static_cast<int>(b.values.size()));
  }
  for (RowMajorMatrix& J : jacobians) jacobian_ptrs.push_back(J.data());
  cost.Evaluate(parameters.data(), out.residual.data(), jacobian_ptrs.data());
  const ceres::EigenQuaternionManifold manifold;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    out.jacobians_ambient.push_back(jacobians[k]);
    if (!blocks[k].quaternion) {
      out.jacobians_tangent.push_back(jacobians[k]);
      continue;
    }
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus_jacobian;
    manifold.PlusJacobian(blocks[k].values.data(), plus_jacobian.data());
    out.jacobians_tangent.push_back(jacobians[k] * plus_jacobian);
  }
  return out;
}

}  // namespace

FactorEvaluation evaluateRelativeFactor(const Eigen::Isometry3d& T_map_i,
                                        const Eigen::Isometry3d& T_map_j,
                                        const Eigen::Isometry3d& T_i_j_meas,
                                        const Matrix6d& information) {
  const Matrix6d sqrt_info = Eigen::LLT<Matrix6d>(information).matrixU();
  std::unique_ptr<ceres::CostFunction> cost(RelativePoseFunctor::create(T_i_j_meas, sqrt_info));
  return evaluate(*cost, {quaternionBlock(T_map_i), vectorBlock(T_map_i.translation()),
                          quaternionBlock(T_map_j), vectorBlock(T_map_j.translation())});
}

FactorEvaluation evaluateGravityFactor(const Eigen::Isometry3d& T_map_imu,
                                       const Eigen::Vector3d& up_imu, double sigma_rad) {
  std::unique_ptr<ceres::CostFunction> cost(GravityPriorFunctor::create(up_imu, sigma_rad));
  return evaluate(*cost, {quaternionBlock(T_map_imu)});
}

FactorEvaluation evaluateGpsFactor(const Eigen::Isometry3d& T_map_imu,
                                   const Eigen::Vector4d& yaw_t_map_enu,
                                   const Eigen::Vector3d& p_node_antenna,
                                   const Eigen::Vector3d& p_enu,
                                   const Eigen::Matrix3d& covariance_enu) {
  const Eigen::Matrix3d L = Eigen::LLT<Eigen::Matrix3d>(covariance_enu).matrixL();
  std::unique_ptr<ceres::CostFunction> cost(GpsFunctor::create(p_node_antenna, p_enu, L.inverse()));
  return evaluate(*cost, {quaternionBlock(T_map_imu), vectorBlock(T_map_imu.translation()),
                          vectorBlock(yaw_t_map_enu)});
}

}  // namespace pointwise_lio::backend::detail
