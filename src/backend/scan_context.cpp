// Scan Context (Kim and Kim, "Scan Context: Egocentric Spatial Descriptor for Place Recognition
// within 3D Point Cloud Map", IROS 2018), written from the paper:
//  - bins: the horizontal disc of radius L_max around the sensor split into N_r rings (equal
//    radial width) x N_s sectors (equal angle); each bin holds the largest height of its points
//    (plus height_offset so that every occupied bin is > 0; 0 marks an empty bin);
//  - ring key: per ring the fraction of occupied sectors (rotation invariant, for candidate
//    pre-selection by a nearest-neighbour search);
//  - distance (eq. 5/6): d(I_q, I_r) = min_n (1/|V|) sum_{j in V} (1 - cos(c_q^j, c_r^{j+n})),
//    the cosine distance of columns (sectors) averaged over the columns that are non-empty in
//    both descriptors, minimised over the column shift n; n* gives the yaw between the scans.
//  - all N_s shifts are evaluated (N_r N_s^2 = 72k multiply-adds for 20 x 60, ~30 us): the
//    paper's coarse pre-alignment by a sector key would save little next to the ICP that
//    verifies every candidate, and could miss the best shift.
#include "pointwise_lio/backend/scan_context.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::backend {
namespace {

constexpr double kPi = 3.14159265358979323846;
/// Heights at or below -height_offset still mark their bin as occupied with this value.
constexpr float kMinOccupied = 1e-3f;

Eigen::VectorXf ringKey(const Eigen::MatrixXf& bins) {
  Eigen::VectorXf key(bins.rows());
  for (int r = 0; r < bins.rows(); ++r) {
    key(r) =
        static_cast<float>((bins.row(r).array() > 0.0f).count()) / static_cast<float>(bins.cols());
  }
  return key;
}

/// Cosine distance of query column j and reference column (j + shift) mod N_s, averaged over
/// the columns non-empty in both; 1 when no column pair is valid.
double shiftedDistance(const ScanContextDescriptor& q, const ScanContextDescriptor& r, int shift,
                       const Eigen::VectorXf& q_norms, const Eigen::VectorXf& r_norms) {
  const int sectors = static_cast<int>(q.bins.cols());
  double sum = 0.0;
  int valid = 0;
  for (int j = 0; j < sectors; ++j) {
    const int k = (j + shift) % sectors;
    if (q_norms(j) <= 0.0f || r_norms(k) <= 0.0f) continue;
    const double cosine = q.bins.col(j).dot(r.bins.col(k)) / (q_norms(j) * r_norms(k));
    sum += 1.0 - cosine;
    ++valid;
  }
  return valid > 0 ? sum / valid : 1.0;
}

}  // namespace

void ScanContextConfig::validate() const {
  using core::requireParam;
  requireParam(rings >= 1 && rings <= 1000, "backend/loop/scan_context/rings", rings,
               "an integer in [1, 1000]");
  requireParam(sectors >= 4 && sectors <= 3600, "backend/loop/scan_context/sectors", sectors,
               "an integer in [4, 3600]");
  requireParam(std::isfinite(max_radius_m) && max_radius_m > 0.0,
               "backend/loop/scan_context/max_radius", max_radius_m, "a finite value > 0 m");
  requireParam(std::isfinite(height_offset_m) && height_offset_m >= 0.0,
               "backend/loop/scan_context/height_offset", height_offset_m, "a finite value >= 0 m");
  requireParam(ring_key_candidates >= 1, "backend/loop/scan_context/candidates",
               ring_key_candidates, "an integer >= 1");
  requireParam(max_distance > 0.0 && max_distance <= 1.0, "backend/loop/scan_context/max_distance",
               max_distance, "a value in (0, 1]");
}

ScanContextDescriptor computeScanContext(const std::vector<Eigen::Vector3f>& points_level,
                                         const ScanContextConfig& config) {
  ScanContextDescriptor d;
  d.bins = Eigen::MatrixXf::Zero(config.rings, config.sectors);
  const double ring_width = config.max_radius_m / config.rings;
  const double sector_width = 2.0 * kPi / config.sectors;
  for (const Eigen::Vector3f& p : points_level) {
    if (!p.allFinite()) continue;
    const double range = std::hypot(p.x(), p.y());
    if (range >= config.max_radius_m || range < 1e-6) continue;
    double azimuth = std::atan2(p.y(), p.x());
    if (azimuth < 0.0) azimuth += 2.0 * kPi;
    const int ring = std::min(config.rings - 1, static_cast<int>(range / ring_width));
    const int sector = std::min(config.sectors - 1, static_cast<int>(azimuth / sector_width));
    const float height = std::max(kMinOccupied, p.z() + static_cast<float>(config.height_offset_m));
    d.bins(ring, sector) = std::max(d.bins(ring, sector), height);
  }
  d.ring_key = ringKey(d.bins);
  return d;
}

double scanContextDistance(const ScanContextDescriptor& query,
                           const ScanContextDescriptor& reference, double* yaw_rad) {
  if (yaw_rad != nullptr) *yaw_rad = 0.0;
  if (query.bins.size() == 0 || query.bins.rows() != reference.bins.rows() ||
      query.bins.cols() != reference.bins.cols()) {
    return 1.0;
  }
  const int sectors = static_cast<int>(query.bins.cols());
  const Eigen::VectorXf q_norms = query.bins.colwise().norm().transpose();
  const Eigen::VectorXf r_norms = reference.bins.colwise().norm().transpose();
  double best = std::numeric_limits<double>::infinity();
  int best_shift = 0;
  for (int shift = 0; shift < sectors; ++shift) {
    const double distance = shiftedDistance(query, reference, shift, q_norms, r_norms);
    if (distance < best) {
      best = distance;
      best_shift = shift;
    }
  }
  if (yaw_rad != nullptr) {
    // Query column j matches reference column j + n: azimuth a in the query is a + n*width
    // in the reference.
    double yaw = best_shift * 2.0 * kPi / sectors;
    if (yaw > kPi) yaw -= 2.0 * kPi;
    *yaw_rad = yaw;
  }
  return std::clamp(best, 0.0, 1.0);
}

}  // namespace pointwise_lio::backend
