// WGS84 geodetic <-> local East-North-Up through GeographicLib::LocalCartesian (kept out of the
// public header so that users of the back-end need no GeographicLib include path).
#include "pointwise_lio/backend/geodetic.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pointwise_lio::backend {

struct LocalEnu::Impl {
  GeographicLib::LocalCartesian local;
};

LocalEnu::LocalEnu(double latitude_deg, double longitude_deg, double altitude_m) {
  const bool ok = std::isfinite(latitude_deg) && std::isfinite(longitude_deg) &&
                  std::isfinite(altitude_m) && std::abs(latitude_deg) <= 90.0;
  if (!ok) {
    throw std::invalid_argument("LocalEnu: invalid origin (lat " + std::to_string(latitude_deg) +
                                " deg, lon " + std::to_string(longitude_deg) + " deg, alt " +
                                std::to_string(altitude_m) + " m)");
  }
  impl_ = std::make_unique<Impl>();
  impl_->local.Reset(latitude_deg, longitude_deg, altitude_m);
}

LocalEnu::~LocalEnu() = default;
LocalEnu::LocalEnu(LocalEnu&&) noexcept = default;
LocalEnu& LocalEnu::operator=(LocalEnu&&) noexcept = default;

Eigen::Vector3d LocalEnu::toEnu(double latitude_deg, double longitude_deg,
                                double altitude_m) const {
  Eigen::Vector3d p_enu;
  impl_->local.Forward(latitude_deg, longitude_deg, altitude_m, p_enu.x(), p_enu.y(), p_enu.z());
  return p_enu;
}

Eigen::Vector3d LocalEnu::toGeodetic(const Eigen::Vector3d& p_enu) const {
  Eigen::Vector3d lla;
  impl_->local.Reverse(p_enu.x(), p_enu.y(), p_enu.z(), lla.x(), lla.y(), lla.z());
  return lla;
}

}  // namespace pointwise_lio::backend
