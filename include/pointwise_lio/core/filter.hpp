// The point-wise error-state EKF (Point-LIO formulation): the state holds the angular rate and
// the specific force, which follow random walks; IMU samples and LiDAR points are measurements,
// each fused at its own time. All updates are scalar and sparse: an IMU channel touches two
// error-state entries, a LiDAR point six (rotation, position), so no matrix is ever inverted.
// With the LiDAR-IMU extrinsic estimated, the error state grows by 6 (state.hpp); its covariance
// is kept as a cross block (24x6) and an own block (6x6) next to the 24x24 one, so a disabled
// extrinsic costs nothing and leaves every result unchanged, and a point touches 12 entries.
#pragma once

#include <Eigen/Core>

#include "pointwise_lio/core/state.hpp"

namespace pointwise_lio::core {

/// Continuous-time noise densities of the process model (std per sqrt(Hz)).
struct ProcessNoise {
  double omega = 50.0;    ///< angular acceleration, rad/s^2/sqrt(Hz)
  double acc = 50.0;      ///< jerk, m/s^3/sqrt(Hz)
  double bg_walk = 1e-4;  ///< rad/s^2/sqrt(Hz)
  double ba_walk = 1e-3;  ///< m/s^3/sqrt(Hz)
  /// Per-axis factors on omega and acc: > 1 on an axis whose IMU channel is saturated, where the
  /// true rate may change faster than any reading shows (a spin-up beyond the gyro's range).
  Eigen::Vector3d omega_scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d acc_scale = Eigen::Vector3d::Ones();

  bool operator==(const ProcessNoise& o) const {
    return omega == o.omega && acc == o.acc && bg_walk == o.bg_walk && ba_walk == o.ba_walk &&
           omega_scale == o.omega_scale && acc_scale == o.acc_scale;
  }
};

/// The non-identity blocks of the discrete error-state transition F = dx+/dx.
struct TransitionBlocks {
  Eigen::Matrix3d rot_rot;    ///< Exp(-omega dt)
  Eigen::Matrix3d rot_omega;  ///< Jr(omega dt) dt
  Eigen::Matrix3d vel_rot;    ///< -R [acc]x dt
  Eigen::Matrix3d vel_acc;    ///< R dt
  double dt = 0.0;            ///< vel_vel = I, pos_vel = I dt, vel_grav = I dt
};

/// Mean of the process model over dt: R <- R Exp(omega dt), p <- p + v dt + a_w dt^2 / 2,
/// v <- v + a_w dt with a_w = R acc + g; biases, gravity, omega and acc stay.
State predictState(const State& x, double dt);
TransitionBlocks transitionBlocks(const State& x, double dt);
/// Dense F built from the blocks (tests and documentation; the filter never forms it).
StateCovariance denseTransition(const TransitionBlocks& F);
/// P <- F P F^T + Q, using only the non-identity blocks of F.
void propagateCovariance(const TransitionBlocks& F, const ProcessNoise& noise,
                         StateCovariance& P);

using CrossCovariance = Eigen::Matrix<double, kStateDim, kExtrinsicDim>;  ///< state x extrinsic
using ExtrinsicCovariance = Eigen::Matrix<double, kExtrinsicDim, kExtrinsicDim>;
/// Cross covariance of the (constant) extrinsic with the state: P_xe <- F P_xe.
void propagateCrossCovariance(const TransitionBlocks& F, CrossCovariance& P_xe);

/// Prior and process noise of the calibration states. A std of 0 keeps that part fixed (e.g. only
/// the time offset estimated).
struct ExtrinsicModel {
  double rotation_std_rad = 0.05;   ///< initial std of dtheta_e per axis
  double translation_std_m = 0.05;  ///< initial std of dp_e per axis
  double time_offset_std_s = 0.0;   ///< initial std of the time offset
  double rotation_walk = 0.0;       ///< random walk, rad/sqrt(s) (0: constant)
  double translation_walk = 0.0;    ///< random walk, m/sqrt(s) (0: constant)
  double time_offset_walk = 0.0;    ///< random walk, s/sqrt(s) (0: constant)
};

/// d residual / d [dtheta, dp, dtheta_e, dp_e, dt] of a LiDAR point with estimated calibration.
constexpr int kPoseExtrinsicDim = 6 + kExtrinsicDim;
using PoseExtrinsicJacobian = Eigen::Matrix<double, kPoseExtrinsicDim, 1>;

/// IMU measurement model: z_gyro = omega + bg + n_g, z_acc = acc + ba + n_a.
struct ImuMeasurementModel {
  Eigen::Vector3d gyro_noise = Eigen::Vector3d::Constant(0.01);  ///< rad/s per sample, per axis
  Eigen::Vector3d accel_noise = Eigen::Vector3d::Constant(0.1);  ///< m/s^2 per sample, per axis
  double gyro_limit = 0.0;      ///< |reading| >= this is saturated (<= 0: none)
  double accel_limit = 0.0;     ///< m/s^2 (<= 0: none)
  /// A saturated reading still says "at least the limit, with this sign": when the predicted
  /// reading is inside the range, it is pulled to the limit (a one-sided, censored measurement).
  bool saturated_bound = true;
};

struct ImuUpdateResult {
  int gyro_used = 0;
  int accel_used = 0;
  int gyro_saturated = 0;
  int accel_saturated = 0;
  unsigned gyro_saturated_axes = 0;   ///< bit i: axis i saturated
  unsigned accel_saturated_axes = 0;
  int bounds_applied = 0;             ///< saturated channels whose prediction was pulled out
};

class PointwiseEkf {
 public:
  /// Sets state and covariance; the extrinsic is not estimated until estimateExtrinsic().
  void reset(const State& x, const StateCovariance& P);
  const State& state() const { return x_; }
  const StateCovariance& covariance() const { return P_; }

  /// Adds the extrinsic to the estimated states (after reset()), uncorrelated with the rest.
  void estimateExtrinsic(const Extrinsic& initial, const ExtrinsicModel& model);
  bool estimatesExtrinsic() const { return has_extrinsic_; }
  /// The estimated extrinsic (meaningful only when estimatesExtrinsic()).
  const Extrinsic& extrinsic() const { return extrinsic_; }
  const CrossCovariance& crossCovariance() const { return P_xe_; }
  const ExtrinsicCovariance& extrinsicCovariance() const { return P_ee_; }

  /// Propagates state and covariance over dt >= 0 (s). The mean always moves to the new time;
  /// with a covariance batch (setCovarianceBatch) the covariance follows once the propagated
  /// time adds up to the batch, in one step with the transition at the current state, and
  /// before every IMU update (flushCovariance).
  void propagate(double dt, const ProcessNoise& noise);
  /// 0 (default): the covariance is propagated with every propagate(). > 0 (s): batched.
  void setCovarianceBatch(double batch_s) { covariance_batch_s_ = batch_s; }
  /// Propagates the covariance over the time the mean moved since the last time it did.
  void flushCovariance();
  /// Fuses the unsaturated channels of one IMU sample (accel already in m/s^2).
  ImuUpdateResult updateImu(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                            const ImuMeasurementModel& model);
  /// Scalar update of a residual r(x) whose Jacobian h = dr/d[dtheta, dp] (1x6) touches only
  /// the pose; the measurement is r = 0 with variance `variance`. Cost O(24 x 6) + rank-1.
  void updatePoseScalar(const Eigen::Matrix<double, 6, 1>& h, double residual, double variance);
  /// Innovation variance h P_pose h^T + variance of such a residual.
  double poseInnovationVariance(const Eigen::Matrix<double, 6, 1>& h, double variance) const;
  /// The same two for a residual that also depends on the estimated extrinsic (requires
  /// estimatesExtrinsic()). Cost O(30 x 12) + rank-1.
  void updatePoseExtrinsicScalar(const PoseExtrinsicJacobian& h, double residual, double variance);
  double poseExtrinsicInnovationVariance(const PoseExtrinsicJacobian& h, double variance) const;

 private:
  /// Scalar update of z = x[i] + x[j] (j < 0: only x[i]) with the given residual.
  void updateTwoEntry(int i, int j, double residual, double variance);
  /// The one-sided update of a saturated channel (z = x[i] + x[j], predicted value given):
  /// returns 1 when the prediction was inside the range and was pulled to the limit.
  int applySaturatedBound(int i, int j, double predicted, double reading, double limit,
                          double variance);
  /// Applies the gain of a scalar update to the extrinsic block, given P h^T split into the
  /// state part (pht, before the update) and the extrinsic part (pht_e).
  void updateExtrinsicBlock(const StateVector& gain, const ExtrinsicVector& pht_e, double s,
                            double correction);

  void propagateCovarianceOver(const TransitionBlocks& F, const ProcessNoise& noise);

  State x_;
  StateCovariance P_ = StateCovariance::Identity();
  double covariance_batch_s_ = 0.0;
  double pending_covariance_dt_ = 0.0;  ///< s the mean moved that the covariance did not yet
  ProcessNoise pending_noise_;          ///< the noise of that interval
  bool has_extrinsic_ = false;
  Extrinsic extrinsic_;
  ExtrinsicModel extrinsic_model_;
  CrossCovariance P_xe_ = CrossCovariance::Zero();
  ExtrinsicCovariance P_ee_ = ExtrinsicCovariance::Zero();
};

}  // namespace pointwise_lio::core
