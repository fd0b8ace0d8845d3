// Helpers of the fault-injection tests: feed a synthetic run to the Pipeline the way a driver
// delivers it, with the IMU samples and scans altered by the test, and score the output.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/core/so3.hpp"
#include "synthetic_world.hpp"

namespace pointwise_lio::core::test {

inline PipelineConfig faultTestConfig() {
  PipelineConfig c;
  c.lidar.extrinsic_translation = {0.0, 0.0, 0.1};
  c.imu.gyro_noise_rad_s = 0.005;
  c.imu.accel_noise_m_s2 = 0.05;
  return c;
}

inline SyntheticConfig noisyWorld(double duration_s) {
  SyntheticConfig sc;
  sc.duration_s = duration_s;
  sc.gyro_noise = 0.005;
  sc.accel_noise = 0.05;
  sc.range_noise = 0.01;
  return sc;
}

struct FaultRun {
  std::vector<Odometry> odometry;
  std::vector<ScanReport> scans;
  std::vector<HealthEvent> events;
  bool all_finite = true;  ///< every odometry finite
  void append(ProcessOutput&& out) {
    for (const Odometry& o : out.odometry) {
      all_finite = all_finite && o.p_world_imu.allFinite() && o.v_world.allFinite() &&
                   o.q_world_imu.coeffs().allFinite() && o.pose_covariance.allFinite() &&
                   o.twist_covariance.allFinite() && std::isfinite(o.t);
    }
    odometry.insert(odometry.end(), out.odometry.begin(), out.odometry.end());
    scans.insert(scans.end(), out.scans.begin(), out.scans.end());
    events.insert(events.end(), out.health_events.begin(), out.health_events.end());
  }
  std::size_t count(HealthFault fault, HealthAction action) const {
    return static_cast<std::size_t>(std::count_if(events.begin(), events.end(), [&](auto& e) {
      return e.fault == fault && e.action == action;
    }));
  }
  bool anyReasonContains(const std::string& text) const {
    return std::any_of(events.begin(), events.end(),
                       [&](auto& e) { return e.reason.find(text) != std::string::npos; });
  }
  /// Max position error against the truth for odometry times (relative to t0) in [from, to].
  double maxError(const SyntheticConfig& sc, double from, double to) const {
    double worst = 0.0;
    for (const Odometry& o : odometry) {
      const double t = o.t - sc.t0;
      if (t < from || t > to) continue;
      worst = std::max(worst, (o.p_world_imu - truePose(sc, t).p_world_imu).norm());
    }
    return worst;
  }
  double lastTime() const { return odometry.empty() ? -1e9 : odometry.back().t; }
};

/// Feeds IMU samples in the given order and each scan once the IMU passed its end, calling
/// process() after every sample, then flush(). `after_imu` (optional) runs after each process().
inline FaultRun feed(Pipeline& pipeline, const std::vector<ImuSample>& imu,
                     const std::vector<Scan>& scans, double scan_period_s,
                     const std::function<void(const ImuSample&)>& after_imu = {}) {
  FaultRun run;
  std::size_t next_scan = 0;
  for (const ImuSample& s : imu) {
    pipeline.addImu(s);
    while (next_scan < scans.size() && scans[next_scan].stamp + scan_period_s <= s.t) {
      pipeline.addScan(scans[next_scan++]);
    }
    run.append(pipeline.process());
    if (after_imu) after_imu(s);
  }
  while (next_scan < scans.size()) pipeline.addScan(scans[next_scan++]);
  run.append(pipeline.flush());
  return run;
}

/// IMU samples with relative time (t - t0) in [from, to) removed.
inline std::vector<ImuSample> withoutImu(const std::vector<ImuSample>& imu,
                                         const SyntheticConfig& sc, double from, double to) {
  std::vector<ImuSample> out;
  for (const ImuSample& s : imu) {
    if (s.t - sc.t0 < from || s.t - sc.t0 >= to) out.push_back(s);
  }
  return out;
}

}  // namespace pointwise_lio::core::test
namespace pointwise_lio::core::test {
inline void printEvents(const FaultRun& run, double t0) {
  for (const HealthEvent& e : run.events)
    printf("  event t=%.3f %s: %s\n", e.t - t0, toString(e.action), e.reason.c_str());
}
}  // namespace pointwise_lio::core::test
