// Time-field interpretation. A relative offset never exceeds about one sweep; an absolute time
// sits near the header stamp (or at least looks like Unix time). Units differ by 1000x, so the
// unit whose sweep span is closest to the configured scan period is unambiguous in practice.
#include "cloud_time.hpp"

#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pointwise_lio::ros1::detail {
namespace {

const char* const kUnits[] = {"s", "ms", "us", "ns"};

std::string defaultUnit(std::uint8_t datatype) {
  const bool is_float = datatype == sensor_msgs::PointField::FLOAT32 ||
                        datatype == sensor_msgs::PointField::FLOAT64;
  return is_float ? "s" : "ns";
}

std::vector<std::string> candidateUnits(const CloudInputConfig& config) {
  if (config.time_unit != "auto") return {config.time_unit};
  return {kUnits, kUnits + 4};
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), fmt, a, b, c);
  return text;
}

double absoluteTolerance(const CloudInputConfig& config) {
  return std::max(1.0, 10.0 * config.scan_period_s);
}

// Relative hypothesis: the unit whose span is closest to the period, among units that keep every
// offset within 1.5 periods of the header stamp.
bool tryRelative(const TimeFieldStats& stats, std::uint8_t datatype,
                 const CloudInputConfig& config, TimeInterpretation& out) {
  const double period = config.scan_period_s;
  const double span = stats.max - stats.min;
  double best_score = std::numeric_limits<double>::infinity();
  for (const auto& unit : candidateUnits(config)) {
    const double k = unitScale(unit);
    if (stats.min * k < -1.5 * period || stats.max * k > 1.5 * period) continue;
    double score = span > 0.0 ? std::abs(std::log(span * k / period)) : 1e9;
    if (unit == defaultUnit(datatype)) score -= 1e-6;  // tie-break (span 0) by datatype
    if (score < best_score) {
      best_score = score;
      out.unit = unit;
      out.confident = span * k >= 0.01 * period;
    }
  }
  out.absolute = false;
  return std::isfinite(best_score);
}

bool tryAbsolute(const TimeFieldStats& stats, std::uint8_t datatype, double header_s,
                 const CloudInputConfig& config, TimeInterpretation& out) {
  const double mid = 0.5 * (stats.min + stats.max);
  const double span = stats.max - stats.min;
  // A sweep's absolute times still span about one period at most.
  auto spanFits = [&](const std::string& unit) {
    return span * unitScale(unit) <= 1.5 * config.scan_period_s;
  };
  double best = std::numeric_limits<double>::infinity();
  for (const auto& unit : candidateUnits(config)) {
    const double gap = std::abs(mid * unitScale(unit) - header_s);
    if (spanFits(unit) && gap <= absoluteTolerance(config) && gap < best) {
      best = gap;
      out.unit = unit;
    }
  }
  if (std::isfinite(best)) {
    out.absolute = true;
    out.confident = true;
    return true;
  }
  // Not near the header: accept float64 values that look like Unix time (1973..2286), i.e. a
  // time field on another clock than the header stamp.
  if (datatype != sensor_msgs::PointField::FLOAT64) return false;
  for (const auto& unit : candidateUnits(config)) {
    const double t = mid * unitScale(unit);
    if (spanFits(unit) && t >= 1e8 && t <= 1e10) {
      out.unit = unit;
      out.absolute = true;
      out.confident = true;
      out.warning = format("per-point times are %.3f s away from the header stamp", t - header_s);
      return true;
    }
  }
  return false;
}

}  // namespace

double unitScale(const std::string& unit) {
  if (unit == "s") return 1.0;
  if (unit == "ms") return 1e-3;
  if (unit == "us") return 1e-6;
  if (unit == "ns") return 1e-9;
  return 0.0;
}

TimeInterpretation interpretTimeField(const TimeFieldStats& stats, std::uint8_t datatype,
                                      double header_s, const CloudInputConfig& config) {
  TimeInterpretation out;
  out.from_config = config.time_unit != "auto" && config.time_reference != "auto";
  if (config.time_reference != "absolute" && tryRelative(stats, datatype, config, out)) {
    return out;
  }
  if (config.time_reference != "relative" && tryAbsolute(stats, datatype, header_s, config, out)) {
    return out;
  }
  // Nothing fits: honour the config, else guess from the datatype, and say so.
  out.unit = config.time_unit != "auto" ? config.time_unit : defaultUnit(datatype);
  out.absolute = config.time_reference == "absolute";
  out.confident = false;
  out.warning = format(
      "per-point times (raw %.6g .. %.6g) fit neither offsets within 1.5 x cloud/scan_period "
      "(%.3f s) nor absolute times near the header stamp; set cloud/time_unit and "
      "cloud/time_reference",
      stats.min, stats.max, config.scan_period_s);
  return out;
}

std::string checkScanTimes(double t_min, double t_max, double header_s,
                           const CloudInputConfig& config) {
  const double span = t_max - t_min;
  if (span > 1.5 * config.scan_period_s) {
    return format(
        "point times span %.4f s, more than 1.5 x cloud/scan_period (%.3f s): check "
        "cloud/time_unit and cloud/scan_period",
        span, config.scan_period_s);
  }
  const double gap = std::max(std::abs(t_min - header_s), std::abs(t_max - header_s));
  if (gap > absoluteTolerance(config)) {
    return format("point times are up to %.3f s away from the header stamp", gap);
  }
  return "";
}

std::vector<double> azimuths(const std::vector<core::TimedPoint>& points) {
  std::vector<double> azimuth(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    azimuth[i] = std::atan2(points[i].p_lidar.y(), points[i].p_lidar.x());
  }
  return azimuth;
}

double azimuthCoverageDeg(const std::vector<double>& azimuth) {
  std::vector<bool> bins(360, false);
  for (double a : azimuth) {
    const int bin = static_cast<int>((a + M_PI) * 180.0 / M_PI);
    bins[std::min(359, std::max(0, bin))] = true;
  }
  return static_cast<double>(std::count(bins.begin(), bins.end(), true));
}

AzimuthTiming azimuthTiming(const std::vector<double>& azimuth, const std::vector<int>& rings,
                            double period_s) {
  AzimuthTiming out;
  const std::size_t n = azimuth.size();
  if (n == 0) return out;

  // Rotation direction: sum of azimuth steps between consecutive returns (of the same ring).
  double travelled = 0.0;
  const bool use_rings = rings.size() == n;
  constexpr int kMaxRings = 4096;  // ring ids beyond this are ignored for the direction
  std::vector<double> last_by_ring(use_rings ? kMaxRings : 0, std::nan(""));
  for (std::size_t i = 0; i < n; ++i) {
    if (use_rings) {
      if (rings[i] < 0 || rings[i] >= kMaxRings) continue;
      double& last = last_by_ring[rings[i]];
      if (!std::isnan(last)) travelled += std::remainder(azimuth[i] - last, 2 * M_PI);
      last = azimuth[i];
    } else if (i > 0) {
      travelled += std::remainder(azimuth[i] - azimuth[i - 1], 2 * M_PI);
    }
  }
  // Unordered points give no clear sum: Velodyne and Ouster spin clockwise seen from above.
  out.direction = travelled > M_PI / 2 ? 1 : -1;

  // Returns in the first half of the message just "behind" the first one (lasers with azimuth
  // offsets within a firing) belong to the sweep start, not its end.
  const double eps = 5.0 * M_PI / 180.0;
  out.offsets_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double angle = std::fmod(out.direction * (azimuth[i] - azimuth[0]), 2 * M_PI);
    if (angle < 0.0) angle += 2 * M_PI;
    if (angle > 2 * M_PI - eps && i < n / 2) angle -= 2 * M_PI;
    out.offsets_s[i] = angle / (2 * M_PI) * period_s;
  }
  out.coverage_deg = azimuthCoverageDeg(azimuth);
  return out;
}

}  // namespace pointwise_lio::ros1::detail
