// Process model of the point-wise EKF: mean prediction and sparse covariance propagation.
#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/so3.hpp"

namespace pointwise_lio::core {
namespace {

// M <- F M for the transition F = I + (blocks); only the rotation, position and velocity rows
// change. Reads the old rows before writing them. M has the 24 state rows and any columns.
template <int Cols>
void applyTransitionRows(const TransitionBlocks& F, Eigen::Matrix<double, kStateDim, Cols>& M) {
  using RowBlock = Eigen::Matrix<double, 3, Cols>;
  const double dt = F.dt;
  const RowBlock rot = M.template middleRows<3>(idx::kRot);
  const RowBlock vel = M.template middleRows<3>(idx::kVel);
  // d(acceleration) rows: a_w error = -R[acc]x dtheta + R dacc + dg  (F.vel_* carry a dt).
  const RowBlock dacc_dt = F.vel_rot * rot + F.vel_acc * M.template middleRows<3>(idx::kAcc) +
                           dt * M.template middleRows<3>(idx::kGrav);
  M.template middleRows<3>(idx::kPos) += dt * vel + 0.5 * dt * dacc_dt;
  M.template middleRows<3>(idx::kVel) += dacc_dt;
  M.template middleRows<3>(idx::kRot) =
      F.rot_rot * rot + F.rot_omega * M.template middleRows<3>(idx::kOmega);
}

}  // namespace

State predictState(const State& x, double dt) {
  State y = x;
  const Eigen::Vector3d a_world = x.R_world_imu * x.acc_imu + x.gravity_world;
  y.R_world_imu = so3::normalize(x.R_world_imu * so3::Exp(x.omega_imu * dt));
  y.p_world_imu = x.p_world_imu + x.v_world * dt + 0.5 * a_world * dt * dt;
  y.v_world = x.v_world + a_world * dt;
  return y;
}

TransitionBlocks transitionBlocks(const State& x, double dt) {
  TransitionBlocks F;
  const Eigen::Vector3d phi = x.omega_imu * dt;
  F.dt = dt;
  F.rot_rot = so3::Exp(-phi);
  F.rot_omega = so3::rightJacobian(phi) * dt;
  F.vel_rot = -x.R_world_imu * so3::hat(x.acc_imu) * dt;
  F.vel_acc = x.R_world_imu * dt;
  return F;
}

StateCovariance denseTransition(const TransitionBlocks& F) {
  StateCovariance M = StateCovariance::Identity();
  applyTransitionRows(F, M);
  return M;
}

void propagateCovariance(const TransitionBlocks& F, const ProcessNoise& noise,
                         StateCovariance& P) {
  // F P F^T = F (F P)^T for symmetric P: two sparse row passes and one transpose.
  applyTransitionRows(F, P);
  P.transposeInPlace();
  applyTransitionRows(F, P);
  // Q: white noise densities integrated over dt on the random-walk states.
  const double dt = F.dt;
  const double q_omega = noise.omega * noise.omega * dt;
  const double q_acc = noise.acc * noise.acc * dt;
  const double q_bg = noise.bg_walk * noise.bg_walk * dt;
  const double q_ba = noise.ba_walk * noise.ba_walk * dt;
  for (int i = 0; i < 3; ++i) {
    P(idx::kOmega + i, idx::kOmega + i) += q_omega * noise.omega_scale[i] * noise.omega_scale[i];
    P(idx::kAcc + i, idx::kAcc + i) += q_acc * noise.acc_scale[i] * noise.acc_scale[i];
    P(idx::kBg + i, idx::kBg + i) += q_bg;
    P(idx::kBa + i, idx::kBa + i) += q_ba;
  }
}

void propagateCrossCovariance(const TransitionBlocks& F, CrossCovariance& P_xe) {
  // The extrinsic rows of F are the identity: the cross block only sees the state rows.
  applyTransitionRows(F, P_xe);
}

void PointwiseEkf::reset(const State& x, const StateCovariance& P) {
  x_ = x;
  P_ = P;
  pending_covariance_dt_ = 0.0;
  has_extrinsic_ = false;
  P_xe_.setZero();
  P_ee_.setZero();
}

void PointwiseEkf::estimateExtrinsic(const Extrinsic& initial, const ExtrinsicModel& model) {
  has_extrinsic_ = true;
  extrinsic_ = initial;
  extrinsic_model_ = model;
  ExtrinsicVector sigma;
  sigma << Eigen::Vector3d::Constant(model.rotation_std_rad),
      Eigen::Vector3d::Constant(model.translation_std_m), model.time_offset_std_s;
  P_ee_ = sigma.cwiseAbs2().asDiagonal();
  // The first map will be built with this extrinsic, so it is anchored to the first LiDAR pose
  // R_L = R R_e, p_L = R p_e + p, not to the IMU: an extrinsic error de moves the IMU pose (and
  // gravity) in the map frame by G de, dx = G de (docs/ESTIMATOR.md). Prior: P + G S G^T.
  // The time offset does not move a map built at rest (its column of G is zero).
  const Eigen::Matrix3d& R = x_.R_world_imu;
  const Eigen::Matrix3d& R_e = initial.R_imu_lidar;
  Eigen::Matrix<double, kStateDim, kExtrinsicDim> G =
      Eigen::Matrix<double, kStateDim, kExtrinsicDim>::Zero();
  G.block<3, 3>(idx::kRot, 0) = -R_e;
  G.block<3, 3>(idx::kPos, 0) = -R * so3::hat(initial.p_imu_lidar) * R_e;
  G.block<3, 3>(idx::kPos, 3) = -R;
  G.block<3, 3>(idx::kGrav, 0) = so3::hat(x_.gravity_world) * R * R_e;
  P_xe_ = G * P_ee_;
  P_ += G * P_ee_ * G.transpose();
}

void PointwiseEkf::propagate(double dt, const ProcessNoise& noise) {
  if (!(dt > 0.0)) return;
  if (covariance_batch_s_ <= 0.0) {
    const TransitionBlocks F = transitionBlocks(x_, dt);
    // Mean: as predictState, reusing Exp(omega dt) = F.rot_rot^T.
    const Eigen::Vector3d a_world = x_.R_world_imu * x_.acc_imu + x_.gravity_world;
    x_.p_world_imu += x_.v_world * dt + 0.5 * a_world * dt * dt;
    x_.v_world += a_world * dt;
    x_.R_world_imu = so3::normalize(x_.R_world_imu * F.rot_rot.transpose());
    return propagateCovarianceOver(F, noise);
  }
  // Batched: over a fraction of a millisecond (the points of one laser firing after another)
  // the transition is the identity to first order; one step over the sum, with the transition
  // at the current state, differs from their product by O(dt^2) terms.
  if (pending_covariance_dt_ > 0.0 && !(noise == pending_noise_)) flushCovariance();
  x_ = predictState(x_, dt);
  pending_covariance_dt_ += dt;
  pending_noise_ = noise;
  if (pending_covariance_dt_ >= covariance_batch_s_) flushCovariance();
}

void PointwiseEkf::flushCovariance() {
  if (!(pending_covariance_dt_ > 0.0)) return;
  const double dt = pending_covariance_dt_;
  pending_covariance_dt_ = 0.0;
  propagateCovarianceOver(transitionBlocks(x_, dt), pending_noise_);
}

void PointwiseEkf::propagateCovarianceOver(const TransitionBlocks& F, const ProcessNoise& noise) {
  const double dt = F.dt;
  propagateCovariance(F, noise, P_);
  if (!has_extrinsic_) return;
  propagateCrossCovariance(F, P_xe_);
  const double q_rot = extrinsic_model_.rotation_walk * extrinsic_model_.rotation_walk * dt;
  const double q_pos = extrinsic_model_.translation_walk * extrinsic_model_.translation_walk * dt;
  for (int i = 0; i < 3; ++i) {
    P_ee_(i, i) += q_rot;
    P_ee_(3 + i, 3 + i) += q_pos;
  }
  P_ee_(6, 6) += extrinsic_model_.time_offset_walk * extrinsic_model_.time_offset_walk * dt;
}

}  // namespace pointwise_lio::core
