// LocalEnu: round trips, known offsets (a degree of latitude/longitude in metres), the origin.
#include "pointwise_lio/backend/geodetic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pointwise_lio::backend {
namespace {

TEST(LocalEnu, OriginMapsToZero) {
  const LocalEnu enu(48.137, 11.575, 520.0);
  EXPECT_LT(enu.toEnu(48.137, 11.575, 520.0).norm(), 1e-9);
}

TEST(LocalEnu, KnownOffsets) {
  const double lat0 = 45.0;
  const LocalEnu enu(lat0, 7.0, 200.0);
  // WGS84 meridian radius of curvature at 45 deg: M = a (1 - e^2) / (1 - e^2 sin^2)^1.5,
  // about 6367.4 km, so 0.001 deg of latitude is 111.13 m north.
  const double a = 6378137.0;
  const double e2 = 6.69437999014e-3;
  const double s2 = std::pow(std::sin(lat0 * M_PI / 180.0), 2);
  const double M = a * (1.0 - e2) / std::pow(1.0 - e2 * s2, 1.5);
  const double N = a / std::sqrt(1.0 - e2 * s2);  // prime vertical radius
  const double deg = 0.001 * M_PI / 180.0;
  const Eigen::Vector3d north = enu.toEnu(lat0 + 0.001, 7.0, 200.0);
  EXPECT_NEAR(north.y(), M * deg, 0.01);
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  EXPECT_NEAR(north.z(), 0.0, 0.01);  // the earth curves away by ~1 mm over 111 m
  EXPECT_NEAR(north.y(), 111.13, 0.02);
  // 0.001 deg of longitude: N cos(lat) * deg east (~78.85 m at 45 deg).
  const Eigen::Vector3d east = enu.toEnu(lat0, 7.001, 200.0);
  EXPECT_NEAR(east.x(), N * std::cos(lat0 * M_PI / 180.0) * deg, 0.01);
  EXPECT_NEAR(east.y(), 0.0, 0.01);
  // Straight up.
  const Eigen::Vector3d up = enu.toEnu(lat0, 7.0, 230.0);
  EXPECT_LT((up - Eigen::Vector3d(0, 0, 30)).norm(), 1e-6);
}

TEST(LocalEnu, RoundTripIsExact) {
  const LocalEnu enu(-33.8688, 151.2093, 30.0);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1500, -800, 12),
        Eigen::Vector3d(-25000, 40000, -150), Eigen::Vector3d(0.01, 0.02, 0.03)}) {
    const Eigen::Vector3d lla = enu.toGeodetic(p);
    const Eigen::Vector3d back = enu.toEnu(lla.x(), lla.y(), lla.z());
    EXPECT_LT((back - p).norm(), 1e-6) << p.transpose();
  }
  // Geodetic -> ENU -> geodetic.
  const Eigen::Vector3d p = enu.toEnu(-33.87, 151.21, 45.0);
  const Eigen::Vector3d lla = enu.toGeodetic(p);
  EXPECT_NEAR(lla.x(), -33.87, 1e-10);
  EXPECT_NEAR(lla.y(), 151.21, 1e-10);
  EXPECT_NEAR(lla.z(), 45.0, 1e-6);
}

TEST(LocalEnu, MovedInstanceKeepsItsOrigin) {
  LocalEnu a(10.0, 20.0, 0.0);
  LocalEnu b(0.0, 0.0, 0.0);
  b = std::move(a);
  EXPECT_LT(b.toEnu(10.0, 20.0, 0.0).norm(), 1e-9);
}

TEST(LocalEnu, RejectsInvalidOrigin) {
  EXPECT_THROW(LocalEnu(91.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(LocalEnu(std::nan(""), 0.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace pointwise_lio::backend
