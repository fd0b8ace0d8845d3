// GPS fixes (WGS84 latitude, longitude, ellipsoidal altitude) to a local East-North-Up frame
// at a fixed origin, through GeographicLib's LocalCartesian.
#pragma once

#include <Eigen/Core>
#include <memory>

namespace pointwise_lio::backend {

class LocalEnu {
 public:
  /// Origin in degrees and metres; throws std::invalid_argument when not finite or when
  /// |latitude| > 90. Points far from the origin keep full accuracy (exact geodetic<->ECEF
  /// conversion, no flat-earth approximation).
  LocalEnu(double latitude_deg, double longitude_deg, double altitude_m);
  ~LocalEnu();
  LocalEnu(LocalEnu&&) noexcept;
  LocalEnu& operator=(LocalEnu&&) noexcept;

  Eigen::Vector3d toEnu(double latitude_deg, double longitude_deg, double altitude_m) const;
  /// Inverse of toEnu: [latitude_deg, longitude_deg, altitude_m].
  Eigen::Vector3d toGeodetic(const Eigen::Vector3d& p_enu) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pointwise_lio::backend
