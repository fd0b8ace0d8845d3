// Scan Context place descriptor (Kim and Kim, IROS 2018, written from the paper): the
// horizontal plane around the sensor split into rings x sectors bins, each holding the highest
// point's height; a rotation-invariant ring key (occupancy per ring) pre-selects candidates and
// the column-shifted cosine distance compares two descriptors and gives the yaw between them.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pointwise_lio::backend {

struct ScanContextConfig {
  int rings = 20;
  int sectors = 60;
  double max_radius_m = 40.0;  ///< points beyond are ignored
  /// Heights are measured from this far below the sensor, so that bins are positive (m).
  double height_offset_m = 2.0;
  int ring_key_candidates = 10;  ///< nearest ring keys compared in full
  double max_distance = 0.25;    ///< accept a descriptor match at or below this (0..1)

  template <class V>
  void visit(V& v) {
    v("rings", rings, "", "Scan Context radial bins");
    v("sectors", sectors, "", "Scan Context angular bins");
    v("max_radius", max_radius_m, "m", "radius of the descriptor");
    v("height_offset", height_offset_m, "m", "added to point heights before binning");
    v("candidates", ring_key_candidates, "", "nearest ring keys compared in full");
    v("max_distance", max_distance, "", "largest descriptor distance of a match (0..1)");
  }
  void validate() const;
};

struct ScanContextDescriptor {
  Eigen::MatrixXf bins;      ///< rings x sectors, max height + offset (0: empty bin)
  Eigen::VectorXf ring_key;  ///< per ring: fraction of occupied sectors
};

/// Builds the descriptor from points in a gravity-aligned frame centred on the sensor
/// (x forward, z up): rotate a keyframe's points by its roll and pitch, not its yaw.
ScanContextDescriptor computeScanContext(const std::vector<Eigen::Vector3f>& points_level,
                                         const ScanContextConfig& config);

/// Column-shifted cosine distance in [0, 1]; `yaw_rad` receives the rotation about z that
/// takes `query`'s frame to `reference`'s (so a point at azimuth a in the query is at
/// a + yaw in the reference).
double scanContextDistance(const ScanContextDescriptor& query,
                           const ScanContextDescriptor& reference, double* yaw_rad);

}  // namespace pointwise_lio::backend
