// Internal: deciding what a per-point time field means (unit, relative or absolute) from its
// datatype and magnitudes, cross-checked against the header stamp and the scan period; and the
// azimuth-based fallback for spinning LiDARs without a time field.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pointwise_lio/core/types.hpp"
#include "pointwise_lio/ros/input_config.hpp"

namespace pointwise_lio::ros1::detail {

/// Seconds per unit: "s" 1, "ms" 1e-3, "us" 1e-6, "ns" 1e-9; 0 for anything else.
double unitScale(const std::string& unit);

struct TimeFieldStats {
  double min = 0.0;  ///< raw field values (finite ones)
  double max = 0.0;
  std::size_t count = 0;
};

struct TimeInterpretation {
  std::string unit;        ///< s, ms, us, ns
  bool absolute = false;
  bool confident = false;  ///< magnitudes fit the period / header unambiguously: keep it
  bool from_config = false;
  std::string warning;     ///< set when nothing fits well
};

/// header_s: header stamp; config supplies time_unit / time_reference overrides and the period.
TimeInterpretation interpretTimeField(const TimeFieldStats& stats, std::uint8_t datatype,
                                      double header_s, const CloudInputConfig& config);

/// Cross-checks converted times (s, absolute) of one scan; returns "" or a warning.
std::string checkScanTimes(double t_min, double t_max, double header_s,
                           const CloudInputConfig& config);

struct AzimuthTiming {
  std::vector<double> offsets_s;  ///< per point from the sweep start, s, about [0, period)
  int direction = -1;             ///< +1 counter-clockwise, -1 clockwise (seen from above)
  double coverage_deg = 0.0;      ///< azimuth degrees covered by points
};

/// atan2(y, x) of every point, rad.
std::vector<double> azimuths(const std::vector<core::TimedPoint>& points);

/// Azimuth degrees covered (1-degree bins).
double azimuthCoverageDeg(const std::vector<double>& azimuth);

/// Per-point offsets from azimuth. rings may be empty; when given (same size), the rotation
/// direction is estimated from consecutive points of the same ring.
AzimuthTiming azimuthTiming(const std::vector<double>& azimuth, const std::vector<int>& rings,
                            double period_s);

}  // namespace pointwise_lio::ros1::detail
