// Scores an estimated trajectory (TUM file: "t x y z qx qy qz qw", the IMU frame in the odometry
// frame) against a ground truth (the simulator's ground_truth.tum: the IMU frame in the world
// frame, on the same clock). ROS-free; used by the bag regression suite and the live rostest.
//
// Figures (each estimate pose is matched with the truth interpolated at its time):
//   ate_m              rms position error after the rigid SE(3) alignment (Horn/Umeyama, no scale)
//   max_error_m        largest position error after that alignment
//   rotation_deg       rms angle of R_truth^T R_align R_estimate after that alignment
//   end_drift_m        position error of the last pose with the estimate anchored at its first
//                      pose (position and heading set to the truth's; roll and pitch are not
//                      touched, so a tilted odometry frame shows): the drift a user sees at the end
//   path_length_m      length of the matched ground-truth path
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rigid_alignment.hpp"

namespace pointwise_lio::regression {

struct StampedPose {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

/// Reads a TUM file; throws naming the file and line of the first malformed line.
inline std::vector<StampedPose> readTumFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<StampedPose> poses;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    StampedPose pose;
    double qx, qy, qz, qw;
    if (!(words >> pose.t >> pose.p.x() >> pose.p.y() >> pose.p.z() >> qx >> qy >> qz >> qw)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not 8 numbers: " + line);
    }
    pose.q = Eigen::Quaterniond(qw, qx, qy, qz).normalized();
    poses.push_back(pose);
  }
  return poses;
}

struct TrajectoryFigures {
  std::size_t matched = 0;  ///< estimate poses inside the ground truth's time span
  double ate_m = 0.0;
  double max_error_m = 0.0;
  double rotation_deg = 0.0;
  double end_drift_m = 0.0;
  double path_length_m = 0.0;
};

/// The truth at `t` (linear in position, slerp in rotation) when two samples at most `max_gap_s`
/// apart bracket it; false otherwise.
inline bool truthAt(const std::vector<StampedPose>& truth, double t, double max_gap_s,
                    StampedPose& out) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const StampedPose& pose, double v) { return pose.t < v; });
  if (it == truth.end()) return false;
  if (it->t == t) {
    out = *it;
    return true;
  }
  if (it == truth.begin() || it->t - (it - 1)->t > max_gap_s) return false;
  const StampedPose& a = *(it - 1);
  const double u = (t - a.t) / (it->t - a.t);
  out.t = t;
  out.p = (1.0 - u) * a.p + u * it->p;
  out.q = a.q.slerp(u, it->q);
  return true;
}

inline double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

inline double angleDeg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI;
}

/// Scores `estimate` against `truth`; a pose is matched when the truth brackets its time with
/// samples at most `max_gap_s` apart. Throws when fewer than 10 poses match.
inline TrajectoryFigures scoreAgainstTruth(const std::vector<StampedPose>& truth,
                                           const std::vector<StampedPose>& estimate,
                                           double max_gap_s = 0.05) {
  std::vector<StampedPose> est, gt;
  for (const StampedPose& e : estimate) {
    StampedPose g;
    if (!truthAt(truth, e.t, max_gap_s, g)) continue;
    est.push_back(e);
    gt.push_back(g);
  }
  if (est.size() < 10) {
    throw std::runtime_error("only " + std::to_string(est.size()) + " of " +
                             std::to_string(estimate.size()) +
                             " estimate poses fall inside the ground truth's time span");
  }
  TrajectoryFigures f;
  f.matched = est.size();
  std::vector<Eigen::Vector3d> p_est, p_gt;
  for (std::size_t i = 0; i < est.size(); ++i) {
    p_est.push_back(est[i].p);
    p_gt.push_back(gt[i].p);
    if (i > 0) f.path_length_m += (gt[i].p - gt[i - 1].p).norm();
  }
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  eval::alignRigid(p_est, p_gt, R, t);
  double sum_p = 0.0, sum_r = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double e = (R * p_est[i] + t - p_gt[i]).norm();
    sum_p += e * e;
    f.max_error_m = std::max(f.max_error_m, e);
    const double r = angleDeg(gt[i].q.toRotationMatrix().transpose() * R *
                              est[i].q.toRotationMatrix());
    sum_r += r * r;
  }
  f.ate_m = std::sqrt(sum_p / est.size());
  f.rotation_deg = std::sqrt(sum_r / est.size());
  // Anchored at the first pose: heading and position of the estimate set to the truth's.
  const Eigen::Matrix3d R_anchor =
      Eigen::AngleAxisd(yawOf(gt.front().q.toRotationMatrix()) -
                            yawOf(est.front().q.toRotationMatrix()),
                        Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  const Eigen::Vector3d t_anchor = gt.front().p - R_anchor * est.front().p;
  f.end_drift_m = (R_anchor * est.back().p + t_anchor - gt.back().p).norm();
  return f;
}

}  // namespace pointwise_lio::regression
