// Private: the Ceres cost functors of the pose graph (autodiff). Parameter blocks:
//  q: unit quaternion R_map_imu in Eigen's memory order [x, y, z, w] (EigenQuaternionManifold),
//  t: p_map_imu (3), enu: T_map_enu as [yaw (rad), tx, ty, tz] (map and ENU are both gravity
//  aligned, so only a rotation about z relates them).
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pointwise_lio/backend/types.hpp"

namespace pointwise_lio::backend::detail {

/// Log of SO(3) of a unit quaternion (Eigen order), the rotation vector (rad); exact for any
/// angle, the shorter way round, and differentiable at the identity.
template <typename T>
Eigen::Matrix<T, 3, 1> quaternionLog(const Eigen::Quaternion<T>& q) {
  const T q_wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  Eigen::Matrix<T, 3, 1> phi;
  ceres::QuaternionToAngleAxis(q_wxyz, phi.data());
  return phi;
}

/// Relative pose: r = sqrt_info * [Log(R_e); p_e] with T_e = T_ij_meas^-1 * T_i^-1 * T_j, the
/// error of the later pose j expressed in the measured frame (SO(3) x R^3 tangent; equal to
/// the SE(3) logarithm to first order). Order [rotation (rad), translation (m)].
struct RelativePoseFunctor {
  RelativePoseFunctor(const Eigen::Isometry3d& T_i_j, const Matrix6d& sqrt_information)
      : q_j_i(Eigen::Quaterniond(T_i_j.rotation()).conjugate()),
        p_i_j(T_i_j.translation()),
        sqrt_info(sqrt_information) {}

  template <typename T>
  bool operator()(const T* q_i_ptr, const T* t_i_ptr, const T* q_j_ptr, const T* t_j_ptr,
                  T* residual_ptr) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_i(q_i_ptr);
    const Eigen::Map<const Eigen::Quaternion<T>> q_j(q_j_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_i(t_i_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_j(t_j_ptr);
    // T_i^-1 T_j (estimate), then the measured pose removed: T_meas^-1 (T_i^-1 T_j).
    const Eigen::Quaternion<T> q_i_inv = q_i.conjugate();
    const Eigen::Quaternion<T> q_ij = q_i_inv * q_j;
    const Eigen::Matrix<T, 3, 1> p_ij = q_i_inv * (t_j - t_i);
    const Eigen::Quaternion<T> q_meas_inv = q_j_i.cast<T>();
    const Eigen::Quaternion<T> q_e = q_meas_inv * q_ij;
    const Eigen::Matrix<T, 3, 1> p_e = q_meas_inv * (p_ij - p_i_j.cast<T>());
    Eigen::Matrix<T, 6, 1> e;
    e << quaternionLog(q_e), p_e;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(residual_ptr);
    residual = sqrt_info.cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Isometry3d& T_i_j,
                                     const Matrix6d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<RelativePoseFunctor, 6, 4, 3, 4, 3>(
        new RelativePoseFunctor(T_i_j, sqrt_information));
  }

  Eigen::Quaterniond q_j_i;  ///< inverse of the measured rotation
  Eigen::Vector3d p_i_j;
  Matrix6d sqrt_info;
};

/// Gravity prior: the node's up direction mapped into the map frame, R_map_imu * up_imu, must
/// be +z. Residual: its x and y components (sin of the tilt error about y and -x) / sigma.
struct GravityPriorFunctor {
  GravityPriorFunctor(const Eigen::Vector3d& up_imu_in, double sigma_rad)
      : up_imu(up_imu_in.normalized()), inv_sigma(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* q_ptr, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_map_imu(q_ptr);
    const Eigen::Matrix<T, 3, 1> up_map = q_map_imu * up_imu.cast<T>();
    residual[0] = T(inv_sigma) * up_map.x();
    residual[1] = T(inv_sigma) * up_map.y();
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector3d& up_imu, double sigma_rad) {
    return new ceres::AutoDiffCostFunction<GravityPriorFunctor, 2, 4>(
        new GravityPriorFunctor(up_imu, sigma_rad));
  }

  Eigen::Vector3d up_imu;
  double inv_sigma;
};

/// GPS: r = L^-1 (R_z(yaw) p_enu + t_map_enu - (p_map_imu + R_map_imu p_node_antenna)) with
/// covariance_enu = L L^T (so |r|^2 is the Mahalanobis distance in ENU).
struct GpsFunctor {
  GpsFunctor(const Eigen::Vector3d& p_node_antenna_in, const Eigen::Vector3d& p_enu_in,
             const Eigen::Matrix3d& inv_sqrt_covariance)
      : p_node_antenna(p_node_antenna_in), p_enu(p_enu_in), whitening(inv_sqrt_covariance) {}

  template <typename T>
  bool operator()(const T* q_ptr, const T* t_ptr, const T* enu_ptr, T* residual_ptr) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_map_imu(q_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_map_imu(t_ptr);
    const T c = cos(enu_ptr[0]);
    const T s = sin(enu_ptr[0]);
    const Eigen::Matrix<T, 3, 1> e = p_enu.cast<T>();
    Eigen::Matrix<T, 3, 1> p_map_fix;  // the fix in the map frame: T_map_enu * p_enu
    p_map_fix << c * e.x() - s * e.y() + enu_ptr[1], s * e.x() + c * e.y() + enu_ptr[2],
        e.z() + enu_ptr[3];
    const Eigen::Matrix<T, 3, 1> p_map_antenna = p_map_imu + q_map_imu * p_node_antenna.cast<T>();
    Eigen::Map<Eigen::Matrix<T, 3, 1>> residual(residual_ptr);
    // ENU frame error: rotate the map-frame difference back by -yaw before whitening.
    const Eigen::Matrix<T, 3, 1> d = p_map_fix - p_map_antenna;
    Eigen::Matrix<T, 3, 1> d_enu;
    d_enu << c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z();
    residual = whitening.cast<T>() * d_enu;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector3d& p_node_antenna,
                                     const Eigen::Vector3d& p_enu,
                                     const Eigen::Matrix3d& inv_sqrt_covariance) {
    return new ceres::AutoDiffCostFunction<GpsFunctor, 3, 4, 3, 4>(
        new GpsFunctor(p_node_antenna, p_enu, inv_sqrt_covariance));
  }

  Eigen::Vector3d p_node_antenna;
  Eigen::Vector3d p_enu;
  Eigen::Matrix3d whitening;
};

}  // namespace pointwise_lio::backend::detail
