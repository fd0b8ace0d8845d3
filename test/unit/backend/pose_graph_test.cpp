// Pose graph: factor residuals and Jacobians (against central differences on the manifold),
// exact recovery of a consistent graph, the closed-form T_map_enu, config and input checks.
#include "pointwise_lio/backend/pose_graph.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "../../../src/backend/pose_graph_eval.hpp"
#include "pointwise_lio/core/config.hpp"
#include "pose_graph_fixtures.hpp"

namespace pointwise_lio::backend {
namespace {

using detail::FactorEvaluation;
using test::makePose;

Eigen::Vector3d randomVector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  return makePose(randomVector(rng, 1.0), randomVector(rng, 5.0));
}

// The tangent of each block as the test defines it, independent of Ceres: a quaternion block
// moves by q <- Exp(2 d) q (EigenQuaternionManifold's documented Plus), a vector block by v + d.
struct Blocks {
  std::vector<Eigen::Isometry3d> rotations;  // quaternion blocks (rotation part used)
  std::vector<Eigen::VectorXd> vectors;      // vector blocks
  std::vector<bool> is_rotation;             // per block, in factor order
};

using Evaluator = std::function<Eigen::VectorXd(const std::vector<Eigen::Isometry3d>&,
                                                const std::vector<Eigen::VectorXd>&)>;

// Central differences of the residual along each tangent direction of each block, compared with
// the tangent Jacobians Ceres computed.
void expectJacobiansMatch(const FactorEvaluation& eval, const Blocks& b, const Evaluator& f) {
  const double h = 1e-6;
  std::size_t r = 0;
  std::size_t v = 0;
  for (std::size_t k = 0; k < b.is_rotation.size(); ++k) {
    const Eigen::MatrixXd& J = eval.jacobians_tangent[k];
    for (int c = 0; c < J.cols(); ++c) {
      auto rot_p = b.rotations, rot_m = b.rotations;
      auto vec_p = b.vectors, vec_m = b.vectors;
      if (b.is_rotation[k]) {
        const Eigen::Vector3d d = Eigen::Vector3d::Unit(c) * h;
        rot_p[r].linear() = makePose(2.0 * d, {0, 0, 0}).linear() * rot_p[r].linear();
        rot_m[r].linear() = makePose(-2.0 * d, {0, 0, 0}).linear() * rot_m[r].linear();
      } else {
        vec_p[v](c) += h;
        vec_m[v](c) -= h;
      }
      const Eigen::VectorXd numeric = (f(rot_p, vec_p) - f(rot_m, vec_m)) / (2.0 * h);
      EXPECT_LT((J.col(c) - numeric).norm(), 1e-5 * (1.0 + numeric.norm()))
          << "block " << k << " column " << c << "\nceres   " << J.col(c).transpose()
          << "\nnumeric " << numeric.transpose();
    }
    b.is_rotation[k] ? ++r : ++v;
  }
}

Matrix6d randomInformation(std::mt19937& rng) {
  Matrix6d A;
  for (int c = 0; c < 6; ++c) A.col(c) << randomVector(rng, 1.0), randomVector(rng, 1.0);
  return A * A.transpose() + Matrix6d::Identity();
}

TEST(PoseGraphFactors, RelativeResidualIsTheErrorOfTheLaterPoseInTheMeasuredFrame) {
  std::mt19937 rng(1);
  const Eigen::Isometry3d T_i = randomPose(rng);
  const Eigen::Isometry3d T_meas = randomPose(rng);
  const Eigen::Vector3d phi(0.02, -0.3, 0.1);
  const Eigen::Vector3d dp(0.5, -1.0, 2.0);
  // T_j = T_i T_meas (R(phi), dp): the error pose is exactly (R(phi), dp).
  const Eigen::Isometry3d T_j = T_i * T_meas * makePose(phi, dp);
  Matrix6d info = Matrix6d::Identity();
  info.diagonal() << 4, 4, 4, 9, 9, 9;
  const FactorEvaluation e = detail::evaluateRelativeFactor(T_i, T_j, T_meas, info);
  Eigen::Matrix<double, 6, 1> expected;
  expected << 2.0 * phi, 3.0 * dp;
  EXPECT_LT((e.residual - expected).norm(), 1e-12) << e.residual.transpose();
  // At the measurement the residual vanishes.
  EXPECT_LT(detail::evaluateRelativeFactor(T_i, T_i * T_meas, T_meas, info).residual.norm(), 1e-12);
}

TEST(PoseGraphFactors, RelativeJacobiansMatchCentralDifferences) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Isometry3d T_meas = randomPose(rng);
    const Matrix6d info = randomInformation(rng);
    const Eigen::Isometry3d T_i = randomPose(rng);
    // T_j off the measurement by up to ~1 rad: the Log is exercised away from zero.
    const Eigen::Isometry3d T_j =
        T_i * T_meas * makePose(randomVector(rng, 0.5), randomVector(rng, 1.0));
    const Blocks b{{T_i, T_j}, {T_i.translation(), T_j.translation()}, {true, false, true, false}};
    const Evaluator f = [&](const auto& rot, const auto& vec) {
      Eigen::Isometry3d A = rot[0], B = rot[1];
      A.translation() = vec[0];
      B.translation() = vec[1];
      return Eigen::VectorXd(detail::evaluateRelativeFactor(A, B, T_meas, info).residual);
    };
    expectJacobiansMatch(detail::evaluateRelativeFactor(T_i, T_j, T_meas, info), b, f);
  }
  // At zero error (the derivative of the Log at the identity).
  const Eigen::Isometry3d T_i = randomPose(rng);
  const Eigen::Isometry3d T_meas = randomPose(rng);
  const Blocks b{{T_i, T_i * T_meas},
                 {T_i.translation(), (T_i * T_meas).translation()},
                 {true, false, true, false}};
  const Evaluator f = [&](const auto& rot, const auto& vec) {
    Eigen::Isometry3d A = rot[0], B = rot[1];
    A.translation() = vec[0];
    B.translation() = vec[1];
    return Eigen::VectorXd(
        detail::evaluateRelativeFactor(A, B, T_meas, Matrix6d::Identity()).residual);
  };
  expectJacobiansMatch(
      detail::evaluateRelativeFactor(T_i, T_i * T_meas, T_meas, Matrix6d::Identity()), b, f);
}

TEST(PoseGraphFactors, GravityResidualAndJacobian) {
  // A pose pitched by 0.1 rad whose up vector is the level one: residual ~ the tilt / sigma.
  const Eigen::Isometry3d T =
      makePose({0.0, 0.0, 0.3}, {1, 2, 3}) * makePose({0.0, 0.1, 0.0}, Eigen::Vector3d::Zero());
  const Eigen::Vector3d up_level = Eigen::Vector3d::UnitZ();
  const FactorEvaluation e = detail::evaluateGravityFactor(T, up_level, 0.01);
  EXPECT_NEAR(e.residual.norm(), std::sin(0.1) / 0.01, 1e-9);
  // The true up (R^T z) gives zero.
  const Eigen::Vector3d up_true = T.rotation().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(detail::evaluateGravityFactor(T, up_true, 0.01).residual.norm(), 1e-12);
  const Blocks b{{T}, {}, {true}};
  const Evaluator f = [&](const auto& rot, const auto&) {
    return Eigen::VectorXd(detail::evaluateGravityFactor(rot[0], up_level, 0.01).residual);
  };
  expectJacobiansMatch(e, b, f);
}

TEST(PoseGraphFactors, GpsResidualAndJacobian) {
  std::mt19937 rng(3);
  const Eigen::Isometry3d T = randomPose(rng);
  const Eigen::Vector3d lever(0.3, -0.1, 0.8);
  const Eigen::Vector4d enu(0.65, 100.0, -40.0, 2.0);
  const Eigen::Isometry3d T_map_enu = makePose({0, 0, enu(0)}, enu.tail<3>());
  const Eigen::Vector3d offset_enu(0.3, -0.4, 1.2);
  // The fix is the antenna position (in ENU) plus a known offset: the residual whitens it.
  const Eigen::Vector3d p_enu = T_map_enu.inverse() * (T * lever) + offset_enu;
  Eigen::Matrix3d cov = Eigen::Vector3d(0.25, 1.0, 4.0).asDiagonal();
  const FactorEvaluation e = detail::evaluateGpsFactor(T, enu, lever, p_enu, cov);
  EXPECT_LT((e.residual - Eigen::Vector3d(0.3 / 0.5, -0.4, 1.2 / 2.0)).norm(), 1e-9)
      << e.residual.transpose();
  cov(0, 1) = cov(1, 0) = 0.3;
  const Blocks b{{T}, {T.translation(), enu}, {true, false, false}};
  const Evaluator f = [&](const auto& rot, const auto& vec) {
    Eigen::Isometry3d A = rot[0];
    A.translation() = vec[0];
    return Eigen::VectorXd(detail::evaluateGpsFactor(A, vec[1], lever, p_enu, cov).residual);
  };
  expectJacobiansMatch(detail::evaluateGpsFactor(T, enu, lever, p_enu, cov), b, f);
}

TEST(PoseGraph, ConsistentEdgesGiveTheExactSolutionFromAPerturbedStart) {
  std::mt19937 rng(4);
  test::Poses truth{makePose({0.01, -0.02, 0.3}, {1, 2, 0.5})};
  for (int k = 1; k < 12; ++k) {
    truth.push_back(truth.back() * makePose(randomVector(rng, 0.3), randomVector(rng, 3.0)));
  }
  PoseGraphConfig config;
  config.max_iterations = 100;
  PoseGraph graph(config);
  for (int k = 0; k < 12; ++k) {
    // Node 0 starts at the truth (it is the fixed anchor); the others up to ~0.3 rad, 2 m off.
    const Eigen::Isometry3d noise = k == 0
                                        ? Eigen::Isometry3d::Identity()
                                        : makePose(randomVector(rng, 0.15), randomVector(rng, 1.0));
    graph.addNode(10 * k, truth[k] * noise);  // ids need not be contiguous
  }
  std::mt19937 info_rng(5);
  for (int k = 0; k + 1 < 12; ++k) {
    graph.addOdometryEdge(10 * k, 10 * (k + 1), test::relative(truth[k], truth[k + 1]),
                          randomInformation(info_rng));
  }
  graph.addLoopEdge(0, 110, test::relative(truth[0], truth[11]),
                    test::diagonalInformation(0.01, 0.1));
  graph.addLoopEdge(30, 80, test::relative(truth[3], truth[8]),
                    test::diagonalInformation(0.01, 0.1));
  EXPECT_EQ(graph.loopEdgeCount(), 2u);
  const PoseGraphSummary summary = graph.optimize();
  EXPECT_TRUE(summary.usable);
  EXPECT_GT(summary.initial_cost, 1.0);
  EXPECT_LT(summary.final_cost, 1e-12);
  for (int k = 0; k < 12; ++k) {
    EXPECT_LT(test::rotationError(graph.pose(10 * k), truth[k]), 1e-7) << "node " << k;
    EXPECT_LT(test::positionError(graph.pose(10 * k), truth[k]), 1e-6) << "node " << k;
  }
  // The anchor did not move (up to the quaternion round trip).
  EXPECT_LT((graph.pose(0).matrix() - truth[0].matrix()).norm(), 1e-14);
}

TEST(PoseGraph, FirstNodeIsTheFixedAnchor) {
  // Two nodes and an edge that disagrees with their start: only the second one moves.
  PoseGraph graph(PoseGraphConfig{});
  const Eigen::Isometry3d T0 = makePose({0.1, 0.2, 0.3}, {4, 5, 6});
  graph.addNode(7, T0);
  graph.addNode(3, T0);
  const Eigen::Isometry3d T_meas = makePose({0, 0, 0.5}, {2, 0, 0});
  graph.addOdometryEdge(7, 3, T_meas, Matrix6d::Identity());
  graph.optimize();
  EXPECT_LT((graph.pose(7).matrix() - T0.matrix()).norm(), 1e-14);
  EXPECT_LT(test::positionError(graph.pose(3), T0 * T_meas), 1e-6);
  EXPECT_EQ(graph.nodeIds(), (std::vector<int>{3, 7}));
}

TEST(PoseGraph, EstimateMapFromEnuRecoversYawAndOffset) {
  std::mt19937 rng(6);
  const Eigen::Isometry3d T_map_enu = makePose({0, 0, 2.5}, {-30, 12, 4});
  std::vector<Eigen::Vector3d> p_map, p_enu;
  for (int k = 0; k < 20; ++k) {
    p_enu.push_back(randomVector(rng, 20.0));
    p_map.push_back(T_map_enu * p_enu.back());
  }
  Eigen::Isometry3d estimate;
  ASSERT_TRUE(estimateMapFromEnu(p_map, p_enu, &estimate));
  EXPECT_LT((estimate.matrix() - T_map_enu.matrix()).norm(), 1e-9);
  // All fixes at one place: the yaw is unobservable.
  const std::vector<Eigen::Vector3d> same(3, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(estimateMapFromEnu(same, same, &estimate));
}

TEST(PoseGraph, RejectsInvalidInput) {
  PoseGraph graph(PoseGraphConfig{});
  graph.addNode(0, Eigen::Isometry3d::Identity());
  graph.addNode(1, Eigen::Isometry3d::Identity());
  EXPECT_THROW(graph.addNode(1, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_THROW(graph.addOdometryEdge(0, 2, Eigen::Isometry3d::Identity(), Matrix6d::Identity()),
               std::invalid_argument);
  EXPECT_THROW(graph.addOdometryEdge(0, 1, Eigen::Isometry3d::Identity(), -Matrix6d::Identity()),
               std::invalid_argument);
  EXPECT_THROW(graph.addGps(1, {0, 0, 0}, {0, 0, 0}, Eigen::Matrix3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(graph.addGravityPrior(0, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(graph.pose(5), std::out_of_range);
}

TEST(PoseGraphConfig, ValidateNamesTheParameter) {
  PoseGraphConfig config;
  EXPECT_NO_THROW(config.validate());
  config.max_iterations = 0;
  try {
    config.validate();
    FAIL() << "max_iterations = 0 accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("backend/graph/max_iterations"), std::string::npos);
  }
  config = PoseGraphConfig{};
  config.loop_robust_scale = 0.0;
  EXPECT_THROW(config.validate(), core::ConfigError);
  config = PoseGraphConfig{};
  config.gravity_prior_sigma_rad = -1.0;  // off, valid
  EXPECT_NO_THROW(config.validate());
  config.max_iterations = -3;
  EXPECT_THROW({ PoseGraph graph(config); }, core::ConfigError);  // the constructor validates
}

}  // namespace
}  // namespace pointwise_lio::backend
