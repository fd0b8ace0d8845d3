// CloudAdapter: PointCloud2 / Livox CustomMsg -> core::Scan with absolute per-point times.
#include "pointwise_lio/ros/cloud_adapter.hpp"

#include <ros/serialization.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cloud_fields.hpp"
#include "cloud_time.hpp"

namespace pointwise_lio::ros1 {
namespace {

// Valid returns of one message in message order; times are filled in afterwards.
struct RawPoints {
  std::vector<core::TimedPoint> points;
  std::vector<double> raw_time;  // only when the cloud has a time field
  std::vector<int> ring;         // only when the cloud has a ring field
};

// A ring id, or -1 (unknown: the azimuth timing skips it) when not finite or outside [0, 65535].
int ringOf(double value) {
  return std::isfinite(value) && value >= 0.0 && value <= 65535.0 ? static_cast<int>(value) : -1;
}

RawPoints readPoints(const sensor_msgs::PointCloud2& msg, const detail::CloudLayout& layout,
                     std::size_t& dropped) {
  RawPoints raw;
  raw.points.reserve(layout.num_points);
  if (layout.time.present) raw.raw_time.reserve(layout.num_points);
  core::TimedPoint point;
  for (std::size_t i = 0; i < layout.num_points; ++i) {
    const std::uint8_t* p = layout.point(msg, i);
    point.p_lidar = Eigen::Vector3f(static_cast<float>(layout.x.read(p)),
                                    static_cast<float>(layout.y.read(p)),
                                    static_cast<float>(layout.z.read(p)));
    const double t = layout.time.present ? layout.time.read(p) : 0.0;
    if (!point.p_lidar.allFinite() || point.p_lidar.squaredNorm() <= 1e-12f ||
        !std::isfinite(t)) {
      ++dropped;
      continue;
    }
    // A non-finite intensity keeps the point with intensity 0 (no scan output carries NaN).
    const double intensity = layout.intensity.present ? layout.intensity.read(p) : 0.0;
    point.intensity = std::isfinite(intensity) ? static_cast<float>(intensity) : 0.0f;
    raw.points.push_back(point);
    if (layout.time.present) raw.raw_time.push_back(t);
    if (layout.ring.present) raw.ring.push_back(ringOf(layout.ring.read(p)));
  }
  // No usable ring id at all: the timing treats the cloud as one without a ring field.
  if (std::all_of(raw.ring.begin(), raw.ring.end(), [](int ring) { return ring < 0; })) {
    raw.ring.clear();
  }
  return raw;
}

std::string unitText(const CloudTimeDecision& d) {
  return d.datatype + ", " + d.unit + ", " + (d.absolute ? "absolute" : "relative");
}

// Times from the time field: interpret once per layout (cached when confident), then convert.
void timeFromField(const std::vector<double>& raw_time, const detail::CloudLayout& layout,
                   double header_s, double stamp, const CloudInputConfig& config,
                   detail::TimeCache& cache, CloudResult& result,
                   std::vector<core::TimedPoint>& points) {
  detail::TimeFieldStats stats{raw_time.front(), raw_time.front(), raw_time.size()};
  for (double t : raw_time) stats.min = std::min(stats.min, t), stats.max = std::max(stats.max, t);
  if (!cache.valid || cache.signature != layout.signature) {
    const auto interpretation =
        detail::interpretTimeField(stats, layout.time.datatype, header_s, config);
    if (!interpretation.warning.empty()) result.warnings.push_back(interpretation.warning);
    cache = {interpretation.confident, layout.signature, interpretation.unit,
             interpretation.absolute, interpretation.from_config};
  }
  auto& d = result.decision;
  d.mode = CloudTimeDecision::Mode::kField;
  d.field = layout.time.name;
  d.datatype = detail::datatypeName(layout.time.datatype);
  d.unit = cache.unit;
  d.absolute = cache.absolute;
  d.from_config = cache.from_config;
  const double k = detail::unitScale(cache.unit);
  // Relative offsets: from the header stamp, or ending at it when cloud/stamp is "end".
  double base = stamp;
  if (!cache.absolute && config.stamp == "end" && stats.max > 0.0) base -= stats.max * k;
  const double shift = cache.absolute ? stamp - header_s : base;
  for (std::size_t i = 0; i < raw_time.size(); ++i) points[i].t = raw_time[i] * k + shift;
  const std::string check = detail::checkScanTimes(stats.min * k + shift, stats.max * k + shift,
                                                   stamp, config);
  if (!check.empty()) result.warnings.push_back(check);
}

// No time field: azimuth over the sweep for spinning LiDARs, else the stamp for every point.
void timeWithoutField(RawPoints& raw, double stamp, const CloudInputConfig& config,
                      CloudResult& result) {
  const std::vector<double> azimuth = detail::azimuths(raw.points);
  bool spinning = config.lidar_kind == "spinning";
  if (config.lidar_kind == "auto") {
    spinning = !raw.ring.empty() || detail::azimuthCoverageDeg(azimuth) > 270.0;
  }
  auto& d = result.decision;
  if (!spinning) {
    d.mode = CloudTimeDecision::Mode::kSingleStamp;
    for (auto& point : raw.points) point.t = stamp;
    return;
  }
  d.mode = CloudTimeDecision::Mode::kAzimuth;
  const auto timing = detail::azimuthTiming(azimuth, raw.ring, config.scan_period_s);
  const double base = config.stamp == "end" ? stamp - config.scan_period_s : stamp;
  for (std::size_t i = 0; i < raw.points.size(); ++i) raw.points[i].t = base + timing.offsets_s[i];
}

}  // namespace

std::string CloudTimeDecision::summary() const {
  std::ostringstream out;
  out << layout << ": ";
  switch (mode) {
    case Mode::kField:
      out << "per-point time from field '" << field << "' (" << unitText(*this) << ", "
          << (from_config ? "configured" : "detected") << ")";
      break;
    case Mode::kAzimuth:
      out << "no per-point time field; times estimated from azimuth over cloud/scan_period "
             "(spinning LiDAR)";
      break;
    case Mode::kSingleStamp:
      out << "no per-point time field; every point gets the header stamp (solid-state or "
             "cloud/lidar_kind: solid_state)";
      break;
  }
  return out.str();
}

bool CloudTimeDecision::operator==(const CloudTimeDecision& o) const {
  return mode == o.mode && field == o.field && datatype == o.datatype && unit == o.unit &&
         absolute == o.absolute && layout == o.layout;
}

CloudAdapter::CloudAdapter(CloudInputConfig config, double min_range_m, double max_range_m)
    : config_(std::move(config)), min_range_m_(min_range_m), max_range_m_(max_range_m) {
  config_.validate();
}

bool CloudAdapter::isLivoxDatatype(const std::string& datatype) {
  return datatype == "livox_ros_driver/CustomMsg" || datatype == "livox_ros_driver2/CustomMsg";
}

bool CloudAdapter::isSupportedDatatype(const std::string& datatype) {
  return datatype == "sensor_msgs/PointCloud2" || isLivoxDatatype(datatype);
}

CloudResult CloudAdapter::convert(const sensor_msgs::PointCloud2& msg, double stamp_override_s) {
  CloudResult result;
  result.points_in = static_cast<std::size_t>(msg.width) * msg.height;
  detail::CloudLayout layout;
  result.error = detail::parseCloudLayout(msg, config_.time_field, layout);
  if (!result.error.empty()) return result;
  const double header_s = msg.header.stamp.toSec();
  const double stamp = std::isfinite(stamp_override_s) ? stamp_override_s : header_s;
  result.scan.stamp = stamp;
  result.frame_id = msg.header.frame_id;
  RawPoints raw = readPoints(msg, layout, result.dropped_invalid);
  if (raw.points.empty()) {
    result.error = "all " + std::to_string(result.points_in) + " points are NaN, Inf or zero";
    return result;
  }
  result.decision.layout = "PointCloud2 [" + layout.fields_text + "]";
  if (layout.time.present) {
    timeFromField(raw.raw_time, layout, header_s, stamp, config_, time_cache_, result,
                  raw.points);
  } else {
    timeWithoutField(raw, stamp, config_, result);
  }
  result.scan.points = std::move(raw.points);
  filterAndFinish(result);
  return result;
}


void CloudAdapter::filterAndFinish(CloudResult& result) {
  auto& points = result.scan.points;
  const bool box = config_.body_box.size() == 6;
  const auto& b = config_.body_box;
  std::size_t kept = 0;
  for (const auto& point : points) {
    const Eigen::Vector3f& p = point.p_lidar;
    const double range = p.norm();
    if (range < min_range_m_ || range > max_range_m_) {
      ++result.dropped_range;
      continue;
    }
    if (box && p.x() >= b[0] && p.y() >= b[1] && p.z() >= b[2] && p.x() <= b[3] &&
        p.y() <= b[4] && p.z() <= b[5]) {
      ++result.dropped_body;
      continue;
    }
    points[kept++] = point;
  }
  points.resize(kept);
  result.ok = true;
  if (points.empty()) {
    result.warnings.push_back("no point of " + std::to_string(result.points_in) +
                              " is left after the range and body-box filters");
  }
  noteDecision(result);
}

void CloudAdapter::noteDecision(CloudResult& result) {
  result.decision_changed = !have_decision_ || !(result.decision == last_decision_);
  have_decision_ = true;
  last_decision_ = result.decision;
  if (result.decision_changed && result.decision.mode != CloudTimeDecision::Mode::kField) {
    result.warnings.push_back(result.decision.summary());
  }
}

}  // namespace pointwise_lio::ros1
