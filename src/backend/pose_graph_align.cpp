// Closed-form initial T_map_enu: the yaw + translation that best maps ENU fixes onto the
// matching map positions (2-D Procrustes on the horizontal components, heights by the mean).
#include <cmath>

#include "pointwise_lio/backend/pose_graph.hpp"

namespace pointwise_lio::backend {

bool estimateMapFromEnu(const std::vector<Eigen::Vector3d>& p_map,
                        const std::vector<Eigen::Vector3d>& p_enu, Eigen::Isometry3d* T_map_enu,
                        double min_spread_m) {
  if (p_map.size() != p_enu.size() || p_map.size() < 2 || T_map_enu == nullptr) return false;
  const double n = static_cast<double>(p_map.size());
  Eigen::Vector3d c_map = Eigen::Vector3d::Zero();
  Eigen::Vector3d c_enu = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < p_map.size(); ++k) {
    c_map += p_map[k] / n;
    c_enu += p_enu[k] / n;
  }
  // yaw = atan2(sum a x b, sum a . b), a = centred ENU xy, b = centred map xy.
  double dot = 0.0;
  double cross = 0.0;
  double spread_sq = 0.0;
  for (std::size_t k = 0; k < p_map.size(); ++k) {
    const Eigen::Vector2d a = (p_enu[k] - c_enu).head<2>();
    const Eigen::Vector2d b = (p_map[k] - c_map).head<2>();
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
    spread_sq += a.squaredNorm() / n;
  }
  if (!std::isfinite(spread_sq) || std::sqrt(spread_sq) < min_spread_m) return false;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(std::atan2(cross, dot), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_map_enu->setIdentity();
  T_map_enu->linear() = R;
  T_map_enu->translation() = c_map - R * c_enu;
  return true;
}

}  // namespace pointwise_lio::backend
