// Loop detection: for each new keyframe, candidates from (a) a radius search over the current
// (corrected) keyframe positions, excluding the last min_time_gap seconds, and (b) Scan Context
// over all older keyframes, which still finds a revisit when drift has moved the position far
// away. Each candidate is verified by point-to-plane ICP of the keyframe against a submap of
// the candidate's neighbours; fitness, overlap, the overlap of the query's structure points
// (non-horizontal surfaces: the ground alone aligns with any other place's ground) and the
// size of the correction decide.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "pointwise_lio/backend/registration.hpp"
#include "pointwise_lio/backend/scan_context.hpp"
#include "pointwise_lio/backend/types.hpp"

namespace pointwise_lio::backend {

struct LoopConfig {
  bool enable = true;
  double search_radius_m = 10.0;    ///< radius search around the keyframe's corrected position
  double min_time_gap_s = 30.0;     ///< a candidate is at least this much older
  bool use_scan_context = true;         ///< also search with the Scan Context descriptor
  int submap_keyframes = 10;        ///< target = candidate +- this many keyframes
  double submap_voxel_m = 0.2;      ///< the ICP target keeps one point per voxel (0: all)
  double max_fitness_rmse_m = 0.1;  ///< verified loop: RMSE of inliers at most
  double min_overlap = 0.5;         ///< verified loop: inlier fraction at least
  /// Verified loop: inlier fraction of the query's structure points (normal > 45 deg from
  /// vertical: walls, trunks, poles) at least; the ground alone aligns anywhere.
  double min_structure_overlap = 0.5;
  int min_structure_points = 100;  ///< a query with fewer structure points is not verified
  /// A loop whose correction (ICP result against the current estimate) is larger than this is
  /// rejected unless it came from Scan Context with a drift this large plausible (m).
  double max_correction_m = 20.0;
  double min_interval_s = 2.0;  ///< at most one accepted loop per this much time
  int radius_candidates = 3;    ///< nearest keyframes of the radius search verified
  int max_verifications = 4;    ///< ICP runs per query at most (radius first)
  /// Floors of the loop edge's std, added to the ICP covariance: J^T J over thousands of points
  /// claims sub-millimetre accuracy, while a submap bent by drift is off by centimetres.
  double min_translation_sigma_m = 0.02;
  double min_rotation_sigma_rad = 0.003;
  ScanContextConfig descriptor;
  IcpConfig icp;

  template <class V>
  void visit(V& v) {
    v("enable", enable, "", "detect loops");
    v("search_radius", search_radius_m, "m", "radius of the position search");
    v("min_time_gap", min_time_gap_s, "s", "youngest candidate age");
    v("use_scan_context", use_scan_context, "", "also search with Scan Context");
    v("submap_keyframes", submap_keyframes, "", "keyframes on each side in the ICP target");
    v("submap_voxel", submap_voxel_m, "m", "voxel size of the ICP target (0: all points)");
    v("max_fitness", max_fitness_rmse_m, "m", "largest inlier RMSE of an accepted loop");
    v("min_overlap", min_overlap, "", "smallest inlier fraction of an accepted loop");
    v("min_structure_overlap", min_structure_overlap, "",
      "smallest inlier fraction of the non-horizontal points of an accepted loop");
    v("min_structure_points", min_structure_points, "",
      "fewest non-horizontal points of a keyframe that can close a loop");
    v("max_correction", max_correction_m, "m", "largest correction a loop may make");
    v("min_interval", min_interval_s, "s", "shortest time between accepted loops");
    v("radius_candidates", radius_candidates, "", "nearest radius-search keyframes verified");
    v("max_verifications", max_verifications, "", "ICP runs per keyframe at most");
    v("min_translation_sigma", min_translation_sigma_m, "m", "floor of a loop edge's std");
    v("min_rotation_sigma", min_rotation_sigma_rad, "rad", "floor of a loop edge's rotation std");
    v.section("scan_context", descriptor);
    v.section("icp", icp);
  }
  void validate() const;
};

struct LoopDetectorStats {
  std::size_t queries = 0;
  std::size_t candidates_radius = 0;
  std::size_t candidates_scan_context = 0;
  std::size_t icp_runs = 0;
  std::size_t accepted = 0;
  std::size_t rejected_fitness = 0;  ///< ICP did not converge, RMSE or overlap failed
  std::size_t rejected_correction = 0;
  std::size_t rejected_structure = 0;  ///< too few structure points or structure overlap
  std::size_t skipped_interval = 0;    ///< queries within min_interval of the last accepted loop
  double last_detect_ms = 0.0;         ///< wall time of the last detect() call
  double total_detect_ms = 0.0;        ///< wall time of all detect() calls
};

/// (I^-1 + S)^-1 for S = diag(rotation_sigma^2 x3, translation_sigma^2 x3), computed without
/// inverting I (Woodbury: I - I (S^-1 + I)^-1 I), so that a degenerate ICP information (a
/// corridor) stays degenerate along its weak axis.
Matrix6d floorLoopInformation(const Matrix6d& information, double min_rotation_sigma_rad,
                              double min_translation_sigma_m);

class LoopDetector {
 public:
  explicit LoopDetector(LoopConfig config);

  /// Registers keyframe `kf` (computes its descriptor; the keyframe is kept by the caller).
  void addKeyframe(const Keyframe& kf);

  /// Looks for a loop of the newest added keyframe. `keyframes` are all keyframes by id
  /// (keyframes[i].id == i) and `T_map_imu` their current corrected poses, same indexing.
  std::optional<LoopClosure> detect(const std::vector<Keyframe>& keyframes,
                                    const std::vector<Eigen::Isometry3d>& T_map_imu);

  const LoopDetectorStats& stats() const { return stats_; }
  const LoopConfig& config() const { return config_; }
  void reset();

 private:
  LoopConfig config_;
  struct Candidate;
  std::vector<Candidate> radiusCandidates(const std::vector<Keyframe>& keyframes,
                                          const std::vector<Eigen::Isometry3d>& T_map_imu) const;
  std::vector<Candidate> scanContextCandidates(const std::vector<Keyframe>& keyframes) const;
  std::optional<LoopClosure> verify(const Candidate& candidate,
                                    const std::vector<Keyframe>& keyframes,
                                    const std::vector<Eigen::Isometry3d>& T_map_imu);
  std::optional<LoopClosure> detectImpl(const std::vector<Keyframe>& keyframes,
                                        const std::vector<Eigen::Isometry3d>& T_map_imu);

  std::vector<ScanContextDescriptor> descriptors_;  ///< by keyframe id
  std::vector<std::vector<bool>> structure_;        ///< by keyframe id: non-horizontal points
  int newest_id_ = -1;                              ///< the keyframe detect() looks at
  LoopDetectorStats stats_;
  double last_accepted_t_ = -1e300;
};

}  // namespace pointwise_lio::backend
