// LiDAR messages -> core::Scan (points in the LiDAR frame, each with its absolute time in s).
// Reads sensor_msgs/PointCloud2 by its field metadata (any order, offsets, datatypes, organised
// or not) and Livox CustomMsg (livox_ros_driver and livox_ros_driver2, received as
// topic_tools::ShapeShifter or raw bytes, no Livox package needed). The adapter never logs: it
// returns what it decided (time field, unit, reference) and any warning or error, and the
// caller logs the decision once (decision_changed) and warnings throttled.
#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <topic_tools/shape_shifter.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pointwise_lio/core/types.hpp"
#include "pointwise_lio/ros/input_config.hpp"

namespace pointwise_lio::ros1 {

/// How point times are obtained; stable across scans of one driver.
struct CloudTimeDecision {
  enum class Mode { kField, kAzimuth, kSingleStamp };
  Mode mode = Mode::kSingleStamp;
  std::string field;      ///< time field name when mode == kField
  std::string datatype;   ///< "uint32", "float64", ...
  std::string unit;       ///< "s", "ms", "us", "ns"
  bool absolute = false;  ///< field holds absolute times (else offsets from the header stamp)
  bool from_config = false;  ///< unit/reference forced by config rather than detected
  std::string layout;     ///< "PointCloud2 x y z intensity t ..." or "livox_ros_driver2/CustomMsg"
  /// One line for the log, e.g. "per-point time from field 't' (uint32, ns, relative)".
  std::string summary() const;
  bool operator==(const CloudTimeDecision& other) const;
};

struct CloudResult {
  bool ok = false;
  std::string error;                  ///< why the message was refused (ok == false)
  core::Scan scan;                    ///< valid points; absolute times, s
  std::string frame_id;               ///< the message header's frame_id
  CloudTimeDecision decision;
  bool decision_changed = false;      ///< first message or layout changed: log the summary
  std::vector<std::string> warnings;  ///< e.g. times outside the scan period; log throttled
  std::size_t points_in = 0;          ///< points in the message
  std::size_t dropped_invalid = 0;    ///< NaN, Inf or (0, 0, 0)
  std::size_t dropped_range = 0;      ///< outside [min_range, max_range]
  std::size_t dropped_body = 0;       ///< inside cloud/body_box
};

namespace detail {
/// The time interpretation kept for one cloud layout once it was decided with confidence.
struct TimeCache {
  bool valid = false;
  std::string signature;  ///< layout it belongs to
  std::string unit = "s";
  bool absolute = false;
  bool from_config = false;
};
}  // namespace detail

class CloudAdapter {
 public:
  /// Points nearer than min_range_m or farther than max_range_m are dropped (pass the core's
  /// lidar/min_range and lidar/max_range).
  explicit CloudAdapter(CloudInputConfig config, double min_range_m = 0.0,
                        double max_range_m = std::numeric_limits<double>::infinity());

  /// stamp_override_s (finite): replaces the header stamp (time_source: receive); absolute
  /// point times are shifted by the same amount.
  CloudResult convert(const sensor_msgs::PointCloud2& msg,
                      double stamp_override_s = std::numeric_limits<double>::quiet_NaN());
  /// Serialized livox_ros_driver(2)/CustomMsg bytes.
  CloudResult convertLivox(const std::uint8_t* data, std::size_t size,
                           const std::string& datatype = "livox_ros_driver2/CustomMsg",
                           double stamp_override_s = std::numeric_limits<double>::quiet_NaN());
  /// PointCloud2 or Livox CustomMsg by the ShapeShifter's datatype; other types are refused.
  CloudResult convert(const topic_tools::ShapeShifter& msg,
                      double stamp_override_s = std::numeric_limits<double>::quiet_NaN());

  static bool isLivoxDatatype(const std::string& datatype);
  static bool isSupportedDatatype(const std::string& datatype);

  const CloudInputConfig& config() const { return config_; }

 private:
  void filterAndFinish(CloudResult& result);
  void noteDecision(CloudResult& result);

  CloudInputConfig config_;
  double min_range_m_;
  double max_range_m_;
  detail::TimeCache time_cache_;
  bool have_decision_ = false;
  CloudTimeDecision last_decision_;
};

}  // namespace pointwise_lio::ros1
