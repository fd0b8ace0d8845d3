#include "pointwise_lio/core/state.hpp"

#include "pointwise_lio/core/so3.hpp"

namespace pointwise_lio::core {

State boxplus(const State& x, const StateVector& dx) {
  State y = x;
  y.R_world_imu = so3::normalize(x.R_world_imu * so3::Exp(dx.segment<3>(idx::kRot)));
  y.p_world_imu += dx.segment<3>(idx::kPos);
  y.v_world += dx.segment<3>(idx::kVel);
  y.bg += dx.segment<3>(idx::kBg);
  y.ba += dx.segment<3>(idx::kBa);
  y.gravity_world += dx.segment<3>(idx::kGrav);
  y.omega_imu += dx.segment<3>(idx::kOmega);
  y.acc_imu += dx.segment<3>(idx::kAcc);
  return y;
}

StateVector boxminus(const State& y, const State& x) {
  StateVector dx;
  dx.segment<3>(idx::kRot) = so3::Log(x.R_world_imu.transpose() * y.R_world_imu);
  dx.segment<3>(idx::kPos) = y.p_world_imu - x.p_world_imu;
  dx.segment<3>(idx::kVel) = y.v_world - x.v_world;
  dx.segment<3>(idx::kBg) = y.bg - x.bg;
  dx.segment<3>(idx::kBa) = y.ba - x.ba;
  dx.segment<3>(idx::kGrav) = y.gravity_world - x.gravity_world;
  dx.segment<3>(idx::kOmega) = y.omega_imu - x.omega_imu;
  dx.segment<3>(idx::kAcc) = y.acc_imu - x.acc_imu;
  return dx;
}

Extrinsic boxplus(const Extrinsic& e, const ExtrinsicVector& de) {
  Extrinsic f;
  f.R_imu_lidar = so3::normalize(e.R_imu_lidar * so3::Exp(de.head<3>()));
  f.p_imu_lidar = e.p_imu_lidar + de.segment<3>(3);
  f.time_offset_s = e.time_offset_s + de[6];
  return f;
}

ExtrinsicVector boxminus(const Extrinsic& f, const Extrinsic& e) {
  ExtrinsicVector de;
  de.head<3>() = so3::Log(e.R_imu_lidar.transpose() * f.R_imu_lidar);
  de.segment<3>(3) = f.p_imu_lidar - e.p_imu_lidar;
  de[6] = f.time_offset_s - e.time_offset_s;
  return de;
}

}  // namespace pointwise_lio::core
