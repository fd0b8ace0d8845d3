// sensor_msgs/NavSatFix -> backend::GpsFix: WGS84 latitude / longitude / ellipsoidal altitude to
// the local East-North-Up frame of the first valid fix (backend::LocalEnu), covariance from
// position_covariance by position_covariance_type. Does not log: a refused fix carries the
// field and the value, the caller logs it (throttled, with the topic).
#pragma once

#include <sensor_msgs/NavSatFix.h>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>

#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/backend/geodetic.hpp"

namespace pointwise_lio::ros1 {

enum class GpsStatus {
  kFix,      ///< converted: `fix` is valid
  kNoFix,    ///< status NO_FIX: ignored, not an error
  kRefused,  ///< a field out of range or not finite: `error` names it
};

struct GpsResult {
  GpsStatus status = GpsStatus::kRefused;
  backend::GpsFix fix;
  std::string error;        ///< kRefused: "latitude = 91 (not in [-90, 90] deg)", ...
  bool set_origin = false;  ///< this fix is the ENU origin (the first valid one)
};

/// Covariance used for each position_covariance_type:
///  - COVARIANCE_TYPE_UNKNOWN (0): gps/default_sigma^2 on the diagonal;
///  - APPROXIMATED (1), DIAGONAL_KNOWN (2): the diagonal of position_covariance;
///  - KNOWN (3): the full matrix (symmetrised).
/// Variances must be finite and >= 0, a KNOWN matrix symmetric; other types are refused. The
/// back-end floors the result at gps/min_sigma and treats an all-zero one as unknown.
class GpsAdapter {
 public:
  explicit GpsAdapter(const backend::GpsConfig& config);
  ~GpsAdapter();
  /// stamp_override_s (finite) replaces the header stamp (time_source: receive).
  GpsResult convert(const sensor_msgs::NavSatFix& msg,
                    double stamp_override_s = std::numeric_limits<double>::quiet_NaN());
  bool hasOrigin() const { return enu_ != nullptr; }
  /// [latitude_deg, longitude_deg, altitude_m] of the ENU origin (zero before the first fix).
  const Eigen::Vector3d& origin() const { return origin_; }

 private:
  backend::GpsConfig config_;
  std::unique_ptr<backend::LocalEnu> enu_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
};

}  // namespace pointwise_lio::ros1
