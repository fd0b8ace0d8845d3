// Online LiDAR-IMU calibration (extrinsic and time offset): the point-to-plane Jacobian w.r.t.
// the calibration against numerical differentiation, and the sparse 31-dim updates / propagation
// against the dense Kalman formulas.
#include <gtest/gtest.h>

#include <random>

#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/lidar_update.hpp"
#include "pointwise_lio/core/so3.hpp"
#include "test_helpers.hpp"

namespace pointwise_lio::core {
namespace {

constexpr int kFull = kStateDim + kExtrinsicDim;
using FullMatrix = Eigen::Matrix<double, kFull, kFull>;
using FullVector = Eigen::Matrix<double, kFull, 1>;

Extrinsic randomExtrinsic(std::mt19937& rng) {
  Extrinsic e;
  e.R_imu_lidar = so3::Exp(test::randomVector(rng, 1.0));
  e.p_imu_lidar = test::randomVector(rng, 0.2);
  return e;  // time offset 0: its products with the other columns are left out of h (dt-small)
}

TEST(Extrinsic, BoxplusBoxminusRoundTrip) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Extrinsic e = randomExtrinsic(rng);
    ExtrinsicVector d;
    d << test::randomVector(rng, 0.5), test::randomVector(rng, 0.1), 0.003 * (i - 25);
    EXPECT_LT((boxminus(boxplus(e, d), e) - d).norm(), 1e-9);
  }
}

TEST(Extrinsic, PointToPlaneJacobianMatchesNumerical) {
  std::mt19937 rng(21);
  for (int i = 0; i < 30; ++i) {
    const State x = test::randomState(rng);
    const Extrinsic e = randomExtrinsic(rng);
    Plane plane;
    plane.normal = test::randomVector(rng, 1.0).normalized();
    plane.d = 2.0;
    const Eigen::Vector3d p_lidar = test::randomVector(rng, 10.0);
    const ExtrinsicVector h = extrinsicJacobian(x, e, p_lidar, plane);
    for (int j = 0; j < kExtrinsicDim; ++j) {
      ExtrinsicVector d = ExtrinsicVector::Zero();
      d[j] = 1e-6;
      const double plus = pointToPlane(x, boxplus(e, d), p_lidar, plane).residual;
      const double minus = pointToPlane(x, boxplus(e, -d), p_lidar, plane).residual;
      EXPECT_NEAR(h[j], (plus - minus) / 2e-6, 1e-6) << "column " << j;
    }
  }
}

// The time-offset column: a point measured dt later than the state's time has moved with the
// sensor (v + R (omega x p_imu)) dt; the Jacobian against central differences of the residual,
// and pointToWorld against the pose propagated by dt with the state's own rates.
TEST(Extrinsic, TimeOffsetMovesThePointWithTheSensor) {
  std::mt19937 rng(31);
  for (int i = 0; i < 30; ++i) {
    State x = test::randomState(rng);
    Extrinsic e = randomExtrinsic(rng);
    const Eigen::Vector3d p_lidar = test::randomVector(rng, 10.0);
    const double dt = 1e-3;
    e.time_offset_s = dt;
    State later = x;
    later.R_world_imu = x.R_world_imu * so3::Exp(x.omega_imu * dt);
    later.p_world_imu = x.p_world_imu + x.v_world * dt;
    Extrinsic e0 = e;
    e0.time_offset_s = 0.0;
    // First order in dt: what is left is the rotation's second-order term |omega|^2 |p| dt^2 / 2
    // (up to ~3e-4 m here), against a first-order motion of |v + R omega x p| dt (~0.04 m).
    const Eigen::Vector3d p_imu = e.R_imu_lidar * p_lidar + e.p_imu_lidar;
    const double second_order = x.omega_imu.squaredNorm() * p_imu.norm() * dt * dt;
    const Eigen::Vector3d moved = pointToWorld(x, e, p_lidar) - pointToWorld(x, e0, p_lidar);
    EXPECT_LT((pointToWorld(x, e, p_lidar) - pointToWorld(later, e0, p_lidar)).norm(),
              second_order);
    EXPECT_GT(moved.norm(), 20.0 * second_order);
  }
}

TEST(Extrinsic, TimeOffsetJacobianMatchesNumerical) {
  std::mt19937 rng(33);
  for (int i = 0; i < 30; ++i) {
    const State x = test::randomState(rng);
    Extrinsic e = randomExtrinsic(rng);
    e.time_offset_s = 0.002 * (i - 15);  // the residual is linear in it
    Plane plane;
    plane.normal = test::randomVector(rng, 1.0).normalized();
    plane.d = -1.0;
    const Eigen::Vector3d p_lidar = test::randomVector(rng, 10.0);
    const ExtrinsicVector h = extrinsicJacobian(x, e, p_lidar, plane);
    ExtrinsicVector d = ExtrinsicVector::Zero();
    d[6] = 1e-5;
    const double plus = pointToPlane(x, boxplus(e, d), p_lidar, plane).residual;
    const double minus = pointToPlane(x, boxplus(e, -d), p_lidar, plane).residual;
    EXPECT_NEAR(h[6], (plus - minus) / 2e-5, 1e-6 * std::max(1.0, std::abs(h[6])));
  }
}

// A prior std of zero keeps that part of the calibration fixed: only the time offset estimated.
TEST(Extrinsic, ZeroPriorKeepsTheExtrinsicFixed) {
  std::mt19937 rng(35);
  PointwiseEkf f;
  f.reset(test::randomState(rng), 1e-2 * StateCovariance::Identity());
  ExtrinsicModel model;
  model.rotation_std_rad = model.translation_std_m = 0.0;
  model.time_offset_std_s = 0.01;
  const Extrinsic e0 = randomExtrinsic(rng);
  f.estimateExtrinsic(e0, model);
  for (int k = 0; k < 20; ++k) {
    PoseExtrinsicJacobian h;
    h << test::randomVector(rng, 1.0), test::randomVector(rng, 1.0), test::randomVector(rng, 1.0),
        test::randomVector(rng, 1.0), test::randomVector(rng, 1.0).x();
    f.updatePoseExtrinsicScalar(h, 0.05, 0.01);
    f.propagate(0.005, ProcessNoise{});
  }
  const ExtrinsicVector d = boxminus(f.extrinsic(), e0);
  EXPECT_LT(d.head<6>().norm(), 1e-12);
  EXPECT_GT(std::abs(d[6]), 1e-5);
}

// A filter estimating the extrinsic, with a random correlated 24x24 covariance (the cross
// terms with the extrinsic come from correlate() below).
struct Augmented {
  PointwiseEkf filter;
};

Augmented randomAugmented(std::mt19937& rng) {
  using Dense = Eigen::Matrix<double, kStateDim, kStateDim>;
  const Dense A = Dense::Random();
  Augmented a;
  a.filter.reset(test::randomState(rng), 0.01 * A * A.transpose() + 1e-3 * Dense::Identity());
  ExtrinsicModel model;
  model.time_offset_std_s = 0.01;
  a.filter.estimateExtrinsic(randomExtrinsic(rng), model);
  return a;
}

FullMatrix fullCovariance(const PointwiseEkf& f) {
  FullMatrix P;
  P.topLeftCorner<kStateDim, kStateDim>() = f.covariance();
  P.topRightCorner<kStateDim, kExtrinsicDim>() = f.crossCovariance();
  P.bottomLeftCorner<kExtrinsicDim, kStateDim>() = f.crossCovariance().transpose();
  P.bottomRightCorner<kExtrinsicDim, kExtrinsicDim>() = f.extrinsicCovariance();
  return P;
}

FullVector fullError(const PointwiseEkf& after, const PointwiseEkf& before) {
  FullVector d;
  d << boxminus(after.state(), before.state()), boxminus(after.extrinsic(), before.extrinsic());
  return d;
}

// Dense scalar Kalman update: returns the correction dx = K r and updates P.
FullVector denseUpdate(FullMatrix& P, const FullVector& h, double r, double var) {
  const FullVector pht = P * h;
  const FullVector K = pht / (h.dot(pht) + var);
  P -= K * pht.transpose();
  return K * r;
}

// Mixes the blocks with a few point updates so that the cross covariance is non-zero.
void correlate(PointwiseEkf& f, std::mt19937& rng) {
  for (int k = 0; k < 5; ++k) {
    PoseExtrinsicJacobian h;
    h << test::randomVector(rng, 1.0), test::randomVector(rng, 1.0), test::randomVector(rng, 1.0),
        test::randomVector(rng, 1.0), 3.0 * test::randomVector(rng, 1.0).x();
    f.updatePoseExtrinsicScalar(h, 0.0, 0.05);
    f.updateImu(f.state().omega_imu + f.state().bg, f.state().acc_imu + f.state().ba,
                ImuMeasurementModel{});
  }
}

TEST(Extrinsic, SparsePointUpdateEqualsDenseUpdate) {
  std::mt19937 rng(8);
  for (int i = 0; i < 10; ++i) {
    Augmented a = randomAugmented(rng);
    correlate(a.filter, rng);
    FullMatrix P = fullCovariance(a.filter);
    PoseExtrinsicJacobian h;
    h << test::randomVector(rng, 1.0), test::randomVector(rng, 1.0), test::randomVector(rng, 1.0),
        test::randomVector(rng, 1.0), 3.0 * test::randomVector(rng, 1.0).x();
    FullVector h_full = FullVector::Zero();
    h_full.head<6>() = h.head<6>();
    h_full.tail<kExtrinsicDim>() = h.tail<kExtrinsicDim>();
    const double r = 0.03, var = 0.01;
    const double s_dense = h_full.dot(P * h_full) + var;
    EXPECT_NEAR(a.filter.poseExtrinsicInnovationVariance(h, var), s_dense, 1e-12 * s_dense);
    const PointwiseEkf before = a.filter;
    const FullVector dx = denseUpdate(P, h_full, -r, var);
    a.filter.updatePoseExtrinsicScalar(h, r, var);
    EXPECT_LT((fullError(a.filter, before) - dx).norm(), 1e-9);
    EXPECT_LT((fullCovariance(a.filter) - P).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Extrinsic, ImuUpdateAlsoCorrectsTheCorrelatedExtrinsic) {
  std::mt19937 rng(9);
  Augmented a = randomAugmented(rng);
  correlate(a.filter, rng);
  FullMatrix P = fullCovariance(a.filter);
  const PointwiseEkf before = a.filter;
  ImuMeasurementModel model;
  const Eigen::Vector3d gyro =
      before.state().omega_imu + before.state().bg + Eigen::Vector3d(0.1, 0, 0);
  const Eigen::Vector3d accel = before.state().acc_imu + before.state().ba;
  a.filter.updateImu(gyro, accel, model);
  // Dense: gyro x (residual 0.1), then the five zero-residual channels, in the filter's order.
  FullVector dx = FullVector::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    FullVector hg = FullVector::Zero(), ha = FullVector::Zero();
    hg[idx::kOmega + axis] = hg[idx::kBg + axis] = 1.0;
    ha[idx::kAcc + axis] = ha[idx::kBa + axis] = 1.0;
    // Linear model: the residual after earlier corrections is the original minus h.dx.
    const double rg = (axis == 0 ? 0.1 : 0.0) - hg.dot(dx);
    dx += denseUpdate(P, hg, rg, model.gyro_noise[axis] * model.gyro_noise[axis]);
    dx += denseUpdate(P, ha, -ha.dot(dx), model.accel_noise[axis] * model.accel_noise[axis]);
  }
  EXPECT_GT(dx.tail<kExtrinsicDim>().norm(), 1e-6);  // the test exercises the cross terms
  EXPECT_LT((fullError(a.filter, before) - dx).norm(), 1e-9);
  EXPECT_LT((fullCovariance(a.filter) - P).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Extrinsic, PropagationEqualsDenseProductWithWalkNoise) {
  std::mt19937 rng(10);
  Augmented a = randomAugmented(rng);
  ExtrinsicModel model;
  model.rotation_walk = 1e-3;
  model.translation_walk = 2e-3;
  model.time_offset_std_s = 0.01;
  model.time_offset_walk = 5e-4;
  a.filter.estimateExtrinsic(a.filter.extrinsic(), model);
  correlate(a.filter, rng);
  FullMatrix P = fullCovariance(a.filter);
  const double dt = 0.01;
  ProcessNoise noise;
  FullMatrix F = FullMatrix::Identity();
  F.topLeftCorner<kStateDim, kStateDim>() = denseTransition(transitionBlocks(a.filter.state(), dt));
  FullMatrix expected = F * P * F.transpose();
  for (int i = 0; i < 3; ++i) {
    expected(idx::kOmega + i, idx::kOmega + i) += noise.omega * noise.omega * dt;
    expected(idx::kAcc + i, idx::kAcc + i) += noise.acc * noise.acc * dt;
    expected(idx::kBg + i, idx::kBg + i) += noise.bg_walk * noise.bg_walk * dt;
    expected(idx::kBa + i, idx::kBa + i) += noise.ba_walk * noise.ba_walk * dt;
    expected(kStateDim + i, kStateDim + i) += 1e-6 * dt;
    expected(kStateDim + 3 + i, kStateDim + 3 + i) += 4e-6 * dt;
  }
  expected(kStateDim + 6, kStateDim + 6) += 2.5e-7 * dt;
  const Extrinsic e0 = a.filter.extrinsic();
  a.filter.propagate(dt, noise);
  EXPECT_LT((fullCovariance(a.filter) - expected).cwiseAbs().maxCoeff(),
            1e-9 * expected.cwiseAbs().maxCoeff());
  EXPECT_LT(boxminus(a.filter.extrinsic(), e0).norm(), 1e-15);  // the mean stays constant
}

TEST(Extrinsic, DisabledFilterHasNoExtrinsicBlockAndResetDisables) {
  std::mt19937 rng(12);
  Augmented a = randomAugmented(rng);
  EXPECT_TRUE(a.filter.estimatesExtrinsic());
  a.filter.reset(test::randomState(rng), StateCovariance::Identity());
  EXPECT_FALSE(a.filter.estimatesExtrinsic());
  EXPECT_EQ(a.filter.extrinsicCovariance().norm(), 0.0);
  EXPECT_EQ(a.filter.crossCovariance().norm(), 0.0);
}

}  // namespace
}  // namespace pointwise_lio::core
