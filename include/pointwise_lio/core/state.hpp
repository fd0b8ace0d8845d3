// The filter state on SO(3) x R^21 and its 24-dim error state.
// Error-state layout (right perturbation of the rotation: R = R_hat Exp(dtheta)):
//   [ dtheta(0:3) dp(3:6) dv(6:9) dbg(9:12) dba(12:15) dg(15:18) domega(18:21) dacc(21:24) ]
// Optionally (filter/estimate_extrinsic) the LiDAR-IMU extrinsic adds a 6-dim block
//   [ dtheta_e(0:3) dp_e(3:6) ]  with  R_imu_lidar = R_hat Exp(dtheta_e),  p_imu_lidar + dp_e.
#pragma once

#include <Eigen/Core>

namespace pointwise_lio::core {

constexpr int kStateDim = 24;
using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateCovariance = Eigen::Matrix<double, kStateDim, kStateDim>;

/// Offsets of each 3-vector block in the error state.
namespace idx {
constexpr int kRot = 0;
constexpr int kPos = 3;
constexpr int kVel = 6;
constexpr int kBg = 9;
constexpr int kBa = 12;
constexpr int kGrav = 15;
constexpr int kOmega = 18;
constexpr int kAcc = 21;
}  // namespace idx

struct State {
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();           ///< gyro bias, rad/s
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();           ///< accel bias, m/s^2
  Eigen::Vector3d gravity_world = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s^2
  Eigen::Vector3d omega_imu = Eigen::Vector3d::Zero();    ///< angular rate, rad/s (bias-free)
  Eigen::Vector3d acc_imu = Eigen::Vector3d::Zero();      ///< specific force, m/s^2 (bias-free)
};

/// The LiDAR's calibration against the IMU: T_imu_lidar as a rotation and a translation
/// (p_imu = R_imu_lidar p_lidar + p_imu_lidar), and the residual time offset of its points:
/// a point stamped t (after lidar/time_offset) was measured at t + time_offset_s.
struct Extrinsic {
  Eigen::Matrix3d R_imu_lidar = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_imu_lidar = Eigen::Vector3d::Zero();  ///< m, LiDAR origin in the IMU frame
  double time_offset_s = 0.0;                             ///< s, estimated online (0: fixed)
};

/// Error of the calibration: [dtheta_e (0:3), dp_e (3:6), dt (6)].
constexpr int kExtrinsicDim = 7;
using ExtrinsicVector = Eigen::Matrix<double, kExtrinsicDim, 1>;

/// x [+] dx: rotation by right multiplication with Exp(dtheta), the rest by addition.
State boxplus(const State& x, const StateVector& dx);
/// y [-] x: the dx with x [+] dx == y.
StateVector boxminus(const State& y, const State& x);
/// e [+] de: R_imu_lidar Exp(de[0:3]), p_imu_lidar + de[3:6], time_offset_s + de[6].
Extrinsic boxplus(const Extrinsic& e, const ExtrinsicVector& de);
/// f [-] e: the de with e [+] de == f.
ExtrinsicVector boxminus(const Extrinsic& f, const Extrinsic& e);

}  // namespace pointwise_lio::core
