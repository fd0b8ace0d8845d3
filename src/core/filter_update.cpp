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
  x_ = boxplus(x_, gain * residual);
  P_.noalias() -= gain * pht.transpose();
}

ImuUpdateResult PointwiseEkf::updateImu(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                                        const ImuMeasurementModel& model) {
  ImuUpdateResult result;
  const double gyro_var = model.gyro_noise * model.gyro_noise;
  const double accel_var = model.accel_noise * model.accel_noise;
  for (int axis = 0; axis < 3; ++axis) {
    if (model.gyro_limit > 0.0 && std::abs(gyro[axis]) >= model.gyro_limit) {
      ++result.gyro_saturated;  // clipped: the reading says nothing beyond "at least the limit"
    } else {
      const double r = gyro[axis] - x_.omega_imu[axis] - x_.bg[axis];
      updateTwoEntry(idx::kOmega + axis, idx::kBg + axis, r, gyro_var);
      ++result.gyro_used;
    }
    if (model.accel_limit > 0.0 && std::abs(accel[axis]) >= model.accel_limit) {
      ++result.accel_saturated;
    } else {
      const double r = accel[axis] - x_.acc_imu[axis] - x_.ba[axis];
      updateTwoEntry(idx::kAcc + axis, idx::kBa + axis, r, accel_var);
      ++result.accel_used;
    }
  }
  // Rank-1 downdates are symmetric only up to rounding; re-symmetrise at the IMU rate.
  P_ = 0.5 * (P_ + P_.transpose()).eval();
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

}  // namespace pointwise_lio::core
