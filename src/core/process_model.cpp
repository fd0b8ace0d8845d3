// Process model of the point-wise EKF: mean prediction and sparse covariance propagation.
#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/so3.hpp"

namespace pointwise_lio::core {
namespace {

using RowBlock = Eigen::Matrix<double, 3, kStateDim>;

// M <- F M for the transition F = I + (blocks); only the rotation, position and velocity rows
// change. Reads the old rows before writing them.
void applyTransitionRows(const TransitionBlocks& F, StateCovariance& M) {
  const double dt = F.dt;
  const RowBlock rot = M.middleRows<3>(idx::kRot);
  const RowBlock vel = M.middleRows<3>(idx::kVel);
  // d(acceleration) rows: a_w error = -R[acc]x dtheta + R dacc + dg  (F.vel_* carry a dt).
  const RowBlock dacc_dt = F.vel_rot * rot + F.vel_acc * M.middleRows<3>(idx::kAcc) +
                           dt * M.middleRows<3>(idx::kGrav);
  M.middleRows<3>(idx::kPos) += dt * vel + 0.5 * dt * dacc_dt;
  M.middleRows<3>(idx::kVel) += dacc_dt;
  M.middleRows<3>(idx::kRot) = F.rot_rot * rot + F.rot_omega * M.middleRows<3>(idx::kOmega);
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
    P(idx::kOmega + i, idx::kOmega + i) += q_omega;
    P(idx::kAcc + i, idx::kAcc + i) += q_acc;
    P(idx::kBg + i, idx::kBg + i) += q_bg;
    P(idx::kBa + i, idx::kBa + i) += q_ba;
  }
}

void PointwiseEkf::reset(const State& x, const StateCovariance& P) {
  x_ = x;
  P_ = P;
}

void PointwiseEkf::propagate(double dt, const ProcessNoise& noise) {
  if (!(dt > 0.0)) return;
  const TransitionBlocks F = transitionBlocks(x_, dt);
  // Mean: as predictState, reusing Exp(omega dt) = F.rot_rot^T.
  const Eigen::Vector3d a_world = x_.R_world_imu * x_.acc_imu + x_.gravity_world;
  x_.p_world_imu += x_.v_world * dt + 0.5 * a_world * dt * dt;
  x_.v_world += a_world * dt;
  x_.R_world_imu = so3::normalize(x_.R_world_imu * F.rot_rot.transpose());
  propagateCovariance(F, noise, P_);
}

}  // namespace pointwise_lio::core
