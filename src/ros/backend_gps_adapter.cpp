// NavSatFix -> GpsFix in the local ENU frame of the first valid fix.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "pointwise_lio/ros/gps_adapter.hpp"

namespace pointwise_lio::ros1 {
namespace {

using sensor_msgs::NavSatFix;

std::string describe(const char* field, double value, const char* expected) {
  std::ostringstream text;
  text << field << " = " << value << " (" << expected << ")";
  return text.str();
}

// "" when the fields are usable, else the first bad one.
std::string checkPosition(const NavSatFix& msg) {
  if (!std::isfinite(msg.latitude) || std::abs(msg.latitude) > 90.0) {
    return describe("latitude", msg.latitude, "not a finite value in [-90, 90] deg");
  }
  if (!std::isfinite(msg.longitude) || std::abs(msg.longitude) > 180.0) {
    return describe("longitude", msg.longitude, "not a finite value in [-180, 180] deg");
  }
  // A receiver without a 3D fix may send NaN: the back-end needs all three coordinates.
  if (!std::isfinite(msg.altitude) || std::abs(msg.altitude) > 1e5) {
    return describe("altitude", msg.altitude, "not a finite ellipsoidal height within 100 km");
  }
  return "";
}

std::string checkCovariance(const NavSatFix& msg) {
  const int type = msg.position_covariance_type;
  if (type < NavSatFix::COVARIANCE_TYPE_UNKNOWN || type > NavSatFix::COVARIANCE_TYPE_KNOWN) {
    return describe("position_covariance_type", type, "not 0 (unknown), 1, 2 or 3 (known)");
  }
  if (type == NavSatFix::COVARIANCE_TYPE_UNKNOWN) return "";
  const auto& c = msg.position_covariance;
  for (int i = 0; i < 9; ++i) {
    const bool diagonal = i % 4 == 0;
    if (!diagonal && type != NavSatFix::COVARIANCE_TYPE_KNOWN) continue;
    const std::string field = "position_covariance[" + std::to_string(i) + "]";
    if (!std::isfinite(c[i]) || (diagonal && c[i] < 0.0)) {
      return describe(field.c_str(), c[i],
                      diagonal ? "a variance: finite and >= 0 m^2" : "not finite");
    }
  }
  if (type == NavSatFix::COVARIANCE_TYPE_KNOWN) {
    for (const auto& [a, b] : {std::pair{1, 3}, std::pair{2, 6}, std::pair{5, 7}}) {
      const double scale = std::max({std::abs(c[a]), std::abs(c[b]), 1e-12});
      if (std::abs(c[a] - c[b]) > 1e-6 * scale + 1e-12) {
        return describe(
            ("position_covariance[" + std::to_string(a) + "]").c_str(), c[a],
            ("not symmetric with [" + std::to_string(b) + "] = " + std::to_string(c[b])).c_str());
      }
    }
  }
  return "";
}

Eigen::Matrix3d covarianceOf(const NavSatFix& msg, const backend::GpsConfig& config) {
  const auto& c = msg.position_covariance;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  switch (msg.position_covariance_type) {
    case NavSatFix::COVARIANCE_TYPE_UNKNOWN:
      covariance.diagonal().setConstant(config.default_sigma_m * config.default_sigma_m);
      break;
    case NavSatFix::COVARIANCE_TYPE_KNOWN:
      covariance = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c.data());
      covariance = 0.5 * (covariance + covariance.transpose()).eval();
      break;
    default:  // APPROXIMATED, DIAGONAL_KNOWN: the diagonal only
      covariance.diagonal() << c[0], c[4], c[8];
  }
  return covariance;
}

}  // namespace

GpsAdapter::GpsAdapter(const backend::GpsConfig& config) : config_(config) {}
GpsAdapter::~GpsAdapter() = default;

GpsResult GpsAdapter::convert(const NavSatFix& msg, double stamp_override_s) {
  GpsResult result;
  if (msg.status.status < sensor_msgs::NavSatStatus::STATUS_FIX) {
    result.status = GpsStatus::kNoFix;
    return result;
  }
  const double t = std::isfinite(stamp_override_s) ? stamp_override_s : msg.header.stamp.toSec();
  result.error = t > 0.0 ? checkPosition(msg) : "header.stamp = 0 (no time)";
  if (result.error.empty()) result.error = checkCovariance(msg);
  if (!result.error.empty()) return result;
  if (!enu_) {
    enu_ = std::make_unique<backend::LocalEnu>(msg.latitude, msg.longitude, msg.altitude);
    origin_ << msg.latitude, msg.longitude, msg.altitude;
    result.set_origin = true;
  }
  result.fix.t = t;
  result.fix.p_enu = enu_->toEnu(msg.latitude, msg.longitude, msg.altitude);
  result.fix.covariance_enu = covarianceOf(msg, config_);
  result.status = GpsStatus::kFix;
  return result;
}

}  // namespace pointwise_lio::ros1
