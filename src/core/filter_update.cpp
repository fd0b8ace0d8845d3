// Measurement updates of the point-wise EKF. Every update is a scalar Kalman update with a
// sparse measurement row, so the gain is P h^T / s and the covariance update a rank-1 downdate.
#include <cmath>

#include "pointwise_lio/core/filter.hpp"

namespace pointwise_lio::core {

void PointwiseEkf::updateTwoEntry(int i, int j, double residual, double variance) {
  // h = e_i (+ e_j): P h^T is one (or the sum of two) covariance column(s).
  StateVector pht = P_.col(i);
  double s = P_(i, i) + variance;
  if (j >= 0) {
    pht += P_.col(j);
    s += P_(j, j) + 2.0 * P_(i, j);
  }
  if (!(s > 0.0)) return;
  const StateVector gain = pht / s;
  if (has_extrinsic_) {
    // h has no extrinsic entries: P_eh = rows i (and j) of the cross block.
    ExtrinsicVector pht_e = P_xe_.row(i).transpose();
    if (j >= 0) pht_e += P_xe_.row(j).transpose();
    updateExtrinsicBlock(gain, pht_e, s, residual);
  }
  x_ = boxplus(x_, gain * residual);
  P_.noalias() -= gain * pht.transpose();
}

void PointwiseEkf::updateExtrinsicBlock(const StateVector& gain, const ExtrinsicVector& pht_e,
                                        double s, double correction) {
  // Full P = [P, P_xe; P_xe^T, P_ee], K = [gain; gain_e]: the blocks of P - K (P h^T)^T.
  const ExtrinsicVector gain_e = pht_e / s;
  extrinsic_ = boxplus(extrinsic_, gain_e * correction);
  P_xe_.noalias() -= gain * pht_e.transpose();
  P_ee_.noalias() -= gain_e * pht_e.transpose();
}

int PointwiseEkf::applySaturatedBound(int i, int j, double predicted, double reading,
                                      double limit, double variance) {
  // The sensor reads (at least) the limit with the reading's sign; a prediction inside the
  // range contradicts it and is pulled to the limit; one beyond it is consistent and left.
  const double sign = reading > 0.0 ? 1.0 : -1.0;
  if (sign * predicted >= limit) return 0;
  updateTwoEntry(i, j, sign * limit - predicted, variance);
  return 1;
}

ImuUpdateResult PointwiseEkf::updateImu(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                                        const ImuMeasurementModel& model) {
  flushCovariance();  // the IMU update needs the covariance at its own time
  ImuUpdateResult result;
  const Eigen::Vector3d gyro_var = model.gyro_noise.cwiseAbs2();
  const Eigen::Vector3d accel_var = model.accel_noise.cwiseAbs2();
  for (int axis = 0; axis < 3; ++axis) {
    if (model.gyro_limit > 0.0 && std::abs(gyro[axis]) >= model.gyro_limit) {
      ++result.gyro_saturated;  // clipped: the reading says nothing beyond "at least the limit"
      result.gyro_saturated_axes |= 1u << axis;
      if (model.saturated_bound) {
        const double predicted = x_.omega_imu[axis] + x_.bg[axis];
        result.bounds_applied += applySaturatedBound(idx::kOmega + axis, idx::kBg + axis, predicted,
                                                     gyro[axis], model.gyro_limit, gyro_var[axis]);
      }
    } else {
      const double r = gyro[axis] - x_.omega_imu[axis] - x_.bg[axis];
      updateTwoEntry(idx::kOmega + axis, idx::kBg + axis, r, gyro_var[axis]);
      ++result.gyro_used;
    }
    if (model.accel_limit > 0.0 && std::abs(accel[axis]) >= model.accel_limit) {
      ++result.accel_saturated;
      result.accel_saturated_axes |= 1u << axis;
      if (model.saturated_bound) {
        const double predicted = x_.acc_imu[axis] + x_.ba[axis];
        result.bounds_applied += applySaturatedBound(idx::kAcc + axis, idx::kBa + axis, predicted,
                                                     accel[axis], model.accel_limit,
                                                     accel_var[axis]);
      }
    } else {
      const double r = accel[axis] - x_.acc_imu[axis] - x_.ba[axis];
      updateTwoEntry(idx::kAcc + axis, idx::kBa + axis, r, accel_var[axis]);
      ++result.accel_used;
    }
  }
  // Rank-1 downdates are symmetric only up to rounding; re-symmetrise at the IMU rate.
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  if (has_extrinsic_) P_ee_ = 0.5 * (P_ee_ + P_ee_.transpose()).eval();
  return result;
}

double PointwiseEkf::poseInnovationVariance(const Eigen::Matrix<double, 6, 1>& h,
                                            double variance) const {
  return h.dot(P_.topLeftCorner<6, 6>() * h) + variance;
}

void PointwiseEkf::updatePoseScalar(const Eigen::Matrix<double, 6, 1>& h, double residual,
                                    double variance) {
  // P h^T: 24x6 times 6x1.
  const StateVector pht = P_.leftCols<6>() * h;
  const double s = h.dot(pht.head<6>()) + variance;
  if (!(s > 0.0)) return;
  const StateVector gain = pht / s;
  x_ = boxplus(x_, gain * (-residual));
  P_.noalias() -= gain * pht.transpose();
}

double PointwiseEkf::poseExtrinsicInnovationVariance(const PoseExtrinsicJacobian& h,
                                                     double variance) const {
  const Eigen::Matrix<double, 6, 1> h_pose = h.head<6>();
  const ExtrinsicVector h_e = h.tail<kExtrinsicDim>();
  return h_pose.dot(P_.topLeftCorner<6, 6>() * h_pose) +
         2.0 * h_pose.dot(P_xe_.topRows<6>() * h_e) + h_e.dot(P_ee_ * h_e) + variance;
}

void PointwiseEkf::updatePoseExtrinsicScalar(const PoseExtrinsicJacobian& h, double residual,
                                             double variance) {
  const Eigen::Matrix<double, 6, 1> h_pose = h.head<6>();
  const ExtrinsicVector h_e = h.tail<kExtrinsicDim>();
  // P h^T split into the state rows (24x6 + 24x6 work) and the extrinsic rows.
  const StateVector pht = P_.leftCols<6>() * h_pose + P_xe_ * h_e;
  const ExtrinsicVector pht_e = P_xe_.topRows<6>().transpose() * h_pose + P_ee_ * h_e;
  const double s = h_pose.dot(pht.head<6>()) + h_e.dot(pht_e) + variance;
  if (!(s > 0.0)) return;
  const StateVector gain = pht / s;
  updateExtrinsicBlock(gain, pht_e, s, -residual);
  x_ = boxplus(x_, gain * (-residual));
  P_.noalias() -= gain * pht.transpose();
}

}  // namespace pointwise_lio::core
