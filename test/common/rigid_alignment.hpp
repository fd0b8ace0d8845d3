// Rigid alignment of an estimated trajectory to the truth (Horn / Umeyama without scale), shared
// by the tests that score trajectories: sim_run.hpp (in-memory runs), the bag regression suite's
// trajectory_score.hpp and the extrinsic pipeline test.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace pointwise_lio::eval {

/// (R, t) minimising sum |R est_i + t - truth_i|^2 over matched positions.
inline void alignRigid(const std::vector<Eigen::Vector3d>& est,
                       const std::vector<Eigen::Vector3d>& truth, Eigen::Matrix3d& R,
                       Eigen::Vector3d& t) {
  const double n = static_cast<double>(est.size());
  Eigen::Vector3d mean_est = Eigen::Vector3d::Zero(), mean_truth = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    mean_est += est[i] / n;
    mean_truth += truth[i] / n;
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    S += (truth[i] - mean_truth) * (est[i] - mean_est).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  R = svd.matrixU() * D * svd.matrixV().transpose();
  t = mean_truth - R * mean_est;
}

/// Rms of |R est + t - truth| after alignRigid; `max_error` (optional) gets the largest one.
inline double alignedRms(const std::vector<Eigen::Vector3d>& est,
                         const std::vector<Eigen::Vector3d>& truth, double* max_error = nullptr) {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  alignRigid(est, truth, R, t);
  double sum = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double e = (R * est[i] + t - truth[i]).norm();
    sum += e * e;
    worst = std::max(worst, e);
  }
  if (max_error) *max_error = worst;
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, est.size())));
}

}  // namespace pointwise_lio::eval
