// Small test helpers: numerical Jacobians on the state manifold and random states.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <random>

#include "pointwise_lio/core/so3.hpp"
#include "pointwise_lio/core/state.hpp"

namespace pointwise_lio::core::test {

inline Eigen::Vector3d randomVector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return Eigen::Vector3d(n(rng), n(rng), n(rng));
}

inline State randomState(std::mt19937& rng) {
  State x;
  x.R_world_imu = so3::Exp(randomVector(rng, 1.0));
  x.p_world_imu = randomVector(rng, 5.0);
  x.v_world = randomVector(rng, 2.0);
  x.bg = randomVector(rng, 0.01);
  x.ba = randomVector(rng, 0.1);
  x.gravity_world = Eigen::Vector3d(0, 0, -9.81) + randomVector(rng, 0.05);
  x.omega_imu = randomVector(rng, 2.0);
  x.acc_imu = randomVector(rng, 3.0);
  return x;
}

/// d f(x [+] dx) [-] f(x) / d dx at dx = 0, central differences.
inline StateCovariance numericalJacobian(const std::function<State(const State&)>& f,
                                         const State& x, double eps = 1e-6) {
  StateCovariance J;
  const State fx = f(x);
  for (int j = 0; j < kStateDim; ++j) {
    StateVector d = StateVector::Zero();
    d[j] = eps;
    const StateVector plus = boxminus(f(boxplus(x, d)), fx);
    const StateVector minus = boxminus(f(boxplus(x, -d)), fx);
    J.col(j) = (plus - minus) / (2.0 * eps);
  }
  return J;
}

}  // namespace pointwise_lio::core::test
