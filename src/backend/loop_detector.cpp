// Loop detection: candidates by position (corrected poses) and by Scan Context, verified by
// point-to-plane ICP of the query keyframe against a submap around the candidate.
//
// Frames: L_i = the roll/pitch part of R_odom_imu of keyframe i (R_odom_imu = Rz(yaw) L_i); the
// descriptor is built from L_i p_imu. A Scan Context yaw psi between query q and match m
// (azimuth a in q's level frame is a + psi in m's) gives the ICP's initial rotation
// R_match_query = L_m^T Rz(psi) L_q with zero translation, independent of the drift.
#include "pointwise_lio/backend/loop_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_set>

#include "loop_detector_structure.hpp"
#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::backend {

struct LoopDetector::Candidate {
  int match_id = -1;
  Eigen::Isometry3d T_match_query_guess = Eigen::Isometry3d::Identity();
  std::string source;
};

namespace {

/// R = Rz(yaw) L: L is R without its yaw (ZYX Euler angles).
Eigen::Matrix3d levelRotation(const Eigen::Matrix3d& R_odom_imu) {
  const double yaw = std::atan2(R_odom_imu(1, 0), R_odom_imu(0, 0));
  return Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_odom_imu;
}

void appendTransformed(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T,
                       std::vector<Eigen::Vector3f>& out) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (const Eigen::Vector3f& p : points) out.push_back(Tf * p);
}

/// One point per voxel of edge `voxel` (the first one seen); voxel <= 0 keeps all.
std::vector<Eigen::Vector3f> voxelThin(std::vector<Eigen::Vector3f> points, double voxel) {
  if (voxel <= 0.0) return points;
  const float inv = static_cast<float>(1.0 / voxel);
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(points.size());
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3f c = (p * inv).array().floor();
    // 21 bits per axis: unique within +-1M voxels.
    const auto key = [](float v) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) & 0x1FFFFF);
    };
    if (seen.insert(key(c.x()) | key(c.y()) << 21 | key(c.z()) << 42).second) out.push_back(p);
  }
  return out;
}

/// Index of the ring keys nearest to `key` among ids [0, count), at most `k`, nearest first.
std::vector<int> nearestRingKeys(const std::vector<ScanContextDescriptor>& descriptors,
                                 const Eigen::VectorXf& key, int count, int k) {
  std::vector<std::pair<float, int>> scored;
  for (int i = 0; i < count; ++i) {
    if (descriptors[i].ring_key.size() != key.size()) continue;
    scored.emplace_back((descriptors[i].ring_key - key).squaredNorm(), i);
  }
  const std::size_t keep = std::min<std::size_t>(k, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + keep, scored.end());
  std::vector<int> ids;
  for (std::size_t i = 0; i < keep; ++i) ids.push_back(scored[i].second);
  return ids;
}

}  // namespace

void LoopConfig::validate() const {
  using core::requireParam;
  requireParam(std::isfinite(search_radius_m) && search_radius_m >= 0.0,
               "backend/loop/search_radius", search_radius_m, "a value >= 0 m (0: off)");
  requireParam(std::isfinite(min_time_gap_s) && min_time_gap_s > 0.0, "backend/loop/min_time_gap",
               min_time_gap_s, "a value > 0 s");
  requireParam(submap_keyframes >= 0, "backend/loop/submap_keyframes", submap_keyframes,
               "an integer >= 0");
  requireParam(std::isfinite(submap_voxel_m) && submap_voxel_m >= 0.0, "backend/loop/submap_voxel",
               submap_voxel_m, "a value >= 0 m (0: all points)");
  requireParam(std::isfinite(max_fitness_rmse_m) && max_fitness_rmse_m > 0.0,
               "backend/loop/max_fitness", max_fitness_rmse_m, "a value > 0 m");
  requireParam(min_overlap > 0.0 && min_overlap <= 1.0, "backend/loop/min_overlap", min_overlap,
               "a fraction in (0, 1]");
  requireParam(min_structure_overlap >= 0.0 && min_structure_overlap <= 1.0,
               "backend/loop/min_structure_overlap", min_structure_overlap, "a fraction in [0, 1]");
  requireParam(min_structure_points >= 0, "backend/loop/min_structure_points", min_structure_points,
               "an integer >= 0");
  requireParam(std::isfinite(max_correction_m) && max_correction_m > 0.0,
               "backend/loop/max_correction", max_correction_m, "a value > 0 m");
  requireParam(std::isfinite(min_interval_s) && min_interval_s >= 0.0, "backend/loop/min_interval",
               min_interval_s, "a value >= 0 s");
  requireParam(radius_candidates >= 0, "backend/loop/radius_candidates", radius_candidates,
               "an integer >= 0");
  requireParam(max_verifications >= 1, "backend/loop/max_verifications", max_verifications,
               "an integer >= 1");
  requireParam(std::isfinite(min_translation_sigma_m) && min_translation_sigma_m > 0.0,
               "backend/loop/min_translation_sigma", min_translation_sigma_m, "a value > 0 m");
  requireParam(std::isfinite(min_rotation_sigma_rad) && min_rotation_sigma_rad > 0.0,
               "backend/loop/min_rotation_sigma", min_rotation_sigma_rad, "a value > 0 rad");
  descriptor.validate();
  icp.validate();
}

Matrix6d floorLoopInformation(const Matrix6d& information, double min_rotation_sigma_rad,
                              double min_translation_sigma_m) {
  Eigen::Matrix<double, 6, 1> s_inverse;
  s_inverse << Eigen::Vector3d::Constant(1.0 / (min_rotation_sigma_rad * min_rotation_sigma_rad)),
      Eigen::Vector3d::Constant(1.0 / (min_translation_sigma_m * min_translation_sigma_m));
  const Matrix6d I = 0.5 * (information + information.transpose());
  Matrix6d M = I;
  M.diagonal() += s_inverse;
  const Matrix6d floored = I - I * M.ldlt().solve(I);
  return 0.5 * (floored + floored.transpose());
}

LoopDetector::LoopDetector(LoopConfig config) : config_(std::move(config)) { config_.validate(); }

void LoopDetector::reset() {
  descriptors_.clear();
  structure_.clear();
  newest_id_ = -1;
  stats_ = LoopDetectorStats{};
  last_accepted_t_ = -1e300;
}

void LoopDetector::addKeyframe(const Keyframe& kf) {
  if (kf.id < 0) return;
  if (descriptors_.size() <= static_cast<std::size_t>(kf.id)) descriptors_.resize(kf.id + 1);
  const Eigen::Matrix3f L = levelRotation(kf.T_odom_imu.linear()).cast<float>();
  std::vector<Eigen::Vector3f> level;
  level.reserve(kf.points_imu.size());
  for (const Eigen::Vector3f& p : kf.points_imu) level.push_back(L * p);
  descriptors_[kf.id] = computeScanContext(level, config_.descriptor);
  if (structure_.size() <= static_cast<std::size_t>(kf.id)) structure_.resize(kf.id + 1);
  structure_[kf.id] = structureMask(level);
  newest_id_ = kf.id;
}

std::optional<LoopClosure> LoopDetector::detect(const std::vector<Keyframe>& keyframes,
                                                const std::vector<Eigen::Isometry3d>& T_map_imu) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<LoopClosure> loop = detectImpl(keyframes, T_map_imu);
  stats_.last_detect_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  stats_.total_detect_ms += stats_.last_detect_ms;
  return loop;
}

std::optional<LoopClosure> LoopDetector::detectImpl(
    const std::vector<Keyframe>& keyframes, const std::vector<Eigen::Isometry3d>& T_map_imu) {
  const int q = newest_id_;
  if (!config_.enable || q < 0 || q >= static_cast<int>(keyframes.size()) ||
      keyframes.size() != T_map_imu.size()) {
    return std::nullopt;
  }
  ++stats_.queries;
  if (keyframes[q].t - last_accepted_t_ < config_.min_interval_s) {
    ++stats_.skipped_interval;
    return std::nullopt;
  }
  std::vector<Candidate> candidates = radiusCandidates(keyframes, T_map_imu);
  stats_.candidates_radius += candidates.size();
  if (config_.use_scan_context) {
    const std::vector<Candidate> sc = scanContextCandidates(keyframes);
    stats_.candidates_scan_context += sc.size();
    candidates.insert(candidates.end(), sc.begin(), sc.end());
  }
  int runs = 0;
  for (const Candidate& candidate : candidates) {
    if (runs++ >= config_.max_verifications) break;
    std::optional<LoopClosure> loop = verify(candidate, keyframes, T_map_imu);
    if (loop) {
      ++stats_.accepted;
      last_accepted_t_ = keyframes[q].t;
      return loop;
    }
  }
  return std::nullopt;
}

std::vector<LoopDetector::Candidate> LoopDetector::radiusCandidates(
    const std::vector<Keyframe>& keyframes, const std::vector<Eigen::Isometry3d>& T_map_imu) const {
  const int q = newest_id_;
  const Eigen::Vector3d p_q = T_map_imu[q].translation();
  std::vector<std::pair<double, int>> near;
  for (int i = 0; i < q; ++i) {
    if (keyframes[q].t - keyframes[i].t < config_.min_time_gap_s) continue;
    const double distance = (T_map_imu[i].translation() - p_q).norm();
    if (distance <= config_.search_radius_m) near.emplace_back(distance, i);
  }
  const std::size_t keep = std::min<std::size_t>(config_.radius_candidates, near.size());
  std::partial_sort(near.begin(), near.begin() + keep, near.end());
  std::vector<Candidate> out;
  for (std::size_t k = 0; k < keep; ++k) {
    const int m = near[k].second;
    out.push_back({m, T_map_imu[m].inverse() * T_map_imu[q], "radius"});
  }
  return out;
}

std::vector<LoopDetector::Candidate> LoopDetector::scanContextCandidates(
    const std::vector<Keyframe>& keyframes) const {
  const int q = newest_id_;
  int old_count = 0;  // keyframes are in time order: [0, old_count) are old enough
  while (old_count < q && keyframes[q].t - keyframes[old_count].t >= config_.min_time_gap_s) {
    ++old_count;
  }
  const ScanContextDescriptor& query = descriptors_[q];
  std::vector<std::pair<double, Candidate>> scored;
  for (int m : nearestRingKeys(descriptors_, query.ring_key, old_count,
                               config_.descriptor.ring_key_candidates)) {
    double yaw = 0.0;
    const double distance = scanContextDistance(query, descriptors_[m], &yaw);
    if (distance > config_.descriptor.max_distance) continue;
    Candidate c{m, Eigen::Isometry3d::Identity(), "scan_context"};
    c.T_match_query_guess.linear() =
        levelRotation(keyframes[m].T_odom_imu.linear()).transpose() *
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        levelRotation(keyframes[q].T_odom_imu.linear());
    scored.emplace_back(distance, c);
  }
  std::sort(scored.begin(), scored.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Candidate> out;
  for (const auto& s : scored) out.push_back(s.second);
  return out;
}

std::optional<LoopClosure> LoopDetector::verify(const Candidate& candidate,
                                                const std::vector<Keyframe>& keyframes,
                                                const std::vector<Eigen::Isometry3d>& T_map_imu) {
  const int q = newest_id_, m = candidate.match_id;
  const int n = static_cast<int>(keyframes.size());
  // Target: the match and its neighbours in the match frame, never keyframes from the query's
  // own recent past (their odometry would "verify" anything).
  std::vector<Eigen::Vector3f> target;
  const Eigen::Isometry3d T_match_map = T_map_imu[m].inverse();
  for (int j = std::max(0, m - config_.submap_keyframes);
       j <= std::min(n - 1, m + config_.submap_keyframes); ++j) {
    if (keyframes[q].t - keyframes[j].t < config_.min_time_gap_s) continue;
    appendTransformed(keyframes[j].points_imu, T_match_map * T_map_imu[j], target);
  }
  target = voxelThin(std::move(target), config_.submap_voxel_m);
  const IcpResult icp = alignPointToPlane(keyframes[q].points_imu, target,
                                          candidate.T_match_query_guess, config_.icp);
  ++stats_.icp_runs;
  if (!icp.converged || icp.fitness_rmse_m > config_.max_fitness_rmse_m ||
      icp.overlap < config_.min_overlap) {
    ++stats_.rejected_fitness;
    return std::nullopt;
  }
  std::size_t structure_points = 0;
  const double structure = structureOverlap(structure_[q], icp.inliers, &structure_points);
  if (static_cast<int>(structure_points) < config_.min_structure_points ||
      structure < config_.min_structure_overlap) {
    ++stats_.rejected_structure;
    return std::nullopt;
  }
  const Eigen::Isometry3d T_estimate = T_match_map * T_map_imu[q];
  if ((icp.T_target_source.translation() - T_estimate.translation()).norm() >
      config_.max_correction_m) {
    ++stats_.rejected_correction;
    return std::nullopt;
  }
  LoopClosure loop;
  loop.match_id = m;
  loop.query_id = q;
  loop.T_match_query = icp.T_target_source;
  loop.information = floorLoopInformation(icp.information, config_.min_rotation_sigma_rad,
                                          config_.min_translation_sigma_m);
  loop.fitness_rmse_m = icp.fitness_rmse_m;
  loop.overlap = icp.overlap;
  loop.source = candidate.source;
  return loop;
}

}  // namespace pointwise_lio::backend
