// Backend::Impl. Two sides:
//  - input side (input_mutex): the odometry buffer, the keyframe selector and the GPS fixes
//    waiting for odometry; runs in the caller's thread inside add*();
//  - graph side: the pose graph, the loop detector, the keyframes and their corrected poses,
//    run by the worker (the background thread, or the caller when !threaded). Only the worker
//    writes the shared members (keyframes, T_map_imu, loops, T_map_odom, stats), and always
//    under state_mutex, so the worker reads them without the lock and getters read them under
//    it. The pose graph and the loop detector are touched by the worker only.
// Lock order: input_mutex before state_mutex.
#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "backend_internal.hpp"
#include "pointwise_lio/backend/backend.hpp"

namespace pointwise_lio::backend {

struct Backend::Impl {
  explicit Impl(BackendConfig c);

  // --- input side (backend.cpp)
  void addOdometry(const core::Odometry& odometry);
  void addScan(const core::ScanReport& scan);
  void addGps(const GpsFix& fix);
  void resolveWaitingGps();
  void submit(detail::Job job);
  void workerLoop();
  void resetLocked();

  // --- graph side (backend_worker.cpp, backend_gps.cpp)
  void run(detail::Job& job);
  void processKeyframe(Keyframe kf);
  void processGps(const detail::GpsJob& job);
  void addGpsFactor(const detail::TiedFix& tied);
  bool alignGps();
  void optimizeAndUpdate(double t_data);
  void updateCorrectionLocked();
  std::size_t nearestKeyframe(double t) const;

  BackendConfig config;

  std::mutex input_mutex;
  KeyframeSelector selector;
  detail::OdometryBuffer odometry;
  std::deque<GpsFix> gps_waiting;  ///< fixes newer than the newest odometry

  mutable std::mutex state_mutex;
  std::condition_variable work_cv;  ///< a job arrived or stop
  std::condition_variable idle_cv;  ///< the worker finished a job
  std::deque<detail::Job> queue;
  bool busy = false;
  bool stop = false;

  std::unique_ptr<PoseGraph> graph;
  LoopDetector detector;
  std::vector<Keyframe> keyframes;           ///< by id
  std::vector<Eigen::Isometry3d> T_map_imu;  ///< corrected keyframe poses, by id
  std::vector<LoopClosure> loops;
  std::vector<detail::TiedFix> gps_unaligned;  ///< tied fixes before T_map_enu exists
  double last_gps_optimize_t = -1e300;
  bool gps_factors_pending = false;  ///< GPS factors added since the last optimise
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_map_enu = Eigen::Isometry3d::Identity();
  BackendStats stats;

  std::thread worker;  ///< last member: started once everything above exists
};

}  // namespace pointwise_lio::backend
