// Runs the Pipeline on a simulated recording while it is being made (sim::simulate with a
// ScanSink): no scan is stored, so long recordings (hundreds of metres, millions of points)
// cost a few MB instead of GBs. Same input order as runPipeline() in sim_run.hpp (each IMU
// sample, then the scans whose last point is not after it, then process()), so the results
// are the same. A hook sees every ProcessOutput (e.g. to feed the back-end).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "sim_run.hpp"

namespace pointwise_lio::regression {

struct StreamedRun {
  sim::Recording recording;              ///< IMU samples and ground truth, no scans
  std::vector<core::Odometry> odometry;  ///< every odometry the pipeline returned
  RunScore score;                        ///< counters and accuracy of `odometry`
};

using ConfigFromRecording = std::function<core::PipelineConfig(const sim::Recording& header)>;
using OutputHook = std::function<void(const core::ProcessOutput& output)>;

/// `make_config` builds the estimator's configuration from the recording header (e.g.
/// setupConfig); `on_output` (optional) sees everything the pipeline returns, in order.
inline StreamedRun runPipelineStreamed(const sim::SimConfig& sim_config,
                                       const ConfigFromRecording& make_config,
                                       const OutputHook& on_output = OutputHook()) {
  StreamedRun run;
  std::unique_ptr<core::Pipeline> pipeline;
  std::size_t next_imu = 0;
  auto collect = [&](core::ProcessOutput&& out) {
    if (on_output) on_output(out);
    run.odometry.insert(run.odometry.end(), out.odometry.begin(), out.odometry.end());
    for (const core::ScanReport& s : out.scans) {
      ++run.score.scans;
      run.score.points_fused += s.points_fused;
      run.score.saturated_gyro += s.saturated_gyro_channels;
      run.score.cpu_ms_per_scan += s.cpu_ms;
    }
  };
  // IMU samples up to and including the first one at or after `t` (runPipeline's order).
  auto feedImuUntil = [&](const sim::Recording& rec, double t, bool process_last) {
    while (next_imu < rec.imu.size()) {
      const core::ImuSample& s = rec.imu[next_imu++];
      pipeline->addImu(s);
      if (s.t >= t) {
        if (process_last) collect(pipeline->process());
        return;
      }
      collect(pipeline->process());
    }
  };
  const sim::ScanSink sink = [&](const sim::Recording& so_far, const core::Scan& scan,
                                 const sim::ScanChannels&) {
    if (!pipeline) pipeline = std::make_unique<core::Pipeline>(make_config(so_far));
    if (scan.points.empty()) return;
    const double t_last = scan.points.back().t;
    // The scan goes in after the first IMU sample at or past its last point; when that
    // sample came with an earlier scan already, it goes in right away.
    if (next_imu == 0 || so_far.imu[next_imu - 1].t < t_last) {
      feedImuUntil(so_far, t_last, false);
    }
    pipeline->addScan(scan);
    if (next_imu > 0 && so_far.imu[next_imu - 1].t >= t_last) collect(pipeline->process());
  };
  run.recording = sim::simulate(sim_config, sink);
  if (!pipeline) pipeline = std::make_unique<core::Pipeline>(make_config(run.recording));
  feedImuUntil(run.recording, std::numeric_limits<double>::infinity(), true);
  collect(pipeline->flush());
  run.score.cpu_s_total = run.score.cpu_ms_per_scan * 1e-3;
  run.score.cpu_ms_per_scan /= std::max<std::size_t>(1, run.score.scans);
  scoreTrajectory(run.recording.ground_truth, run.odometry, run.score);
  return run;
}

}  // namespace pointwise_lio::regression
