// NodeBackend: the back-end inside LioNode (node_backend.hpp).
#include <sensor_msgs/NavSatFix.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <tuple>

#include "pointwise_lio/ros/backend_bridge.hpp"
#include "pointwise_lio/ros/gps_adapter.hpp"
#include "pointwise_lio/ros/lio_node.hpp"
#include "pointwise_lio/ros/node_backend.hpp"

namespace pointwise_lio::ros1 {
namespace {

constexpr int kGpsQueue = 50;

struct GpsCounters {
  std::size_t received = 0;
  std::size_t no_fix = 0;
  std::size_t refused = 0;
  std::string last_error;
  std::string origin;  ///< "lat, lon, alt" of the ENU origin, "" before the first fix
};

class NodeBackendImpl final : public NodeBackend {
 public:
  NodeBackendImpl(ros::NodeHandle nh, ros::NodeHandle pnh, const backend::BackendConfig& config,
                  const NodeConfig& node, const InputConfig& input)
      : nh_(std::move(nh)),
        pnh_(std::move(pnh)),
        node_(node),
        input_(input),
        backend_(config),
        gps_(config.gps) {
    path_pub_ = pnh_.advertise<nav_msgs::Path>("corrected_path", 1, true);
    path_timer_ = nh_.createSteadyTimer(ros::WallDuration(node_.corrected_path_period_s),
                                        &NodeBackendImpl::publishPath, this);
    if (node_.global_map_period_s > 0.0) {
      map_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("global_map", 1, true);
      map_timer_ = nh_.createSteadyTimer(ros::WallDuration(node_.global_map_period_s),
                                         &NodeBackendImpl::publishGlobalMap, this);
    }
    if (config.gps.enable) {
      gps_sub_ = nh_.subscribe(node_.gps_topic, kGpsQueue, &NodeBackendImpl::gpsCallback, this);
    }
    ROS_INFO_STREAM("pointwise_lio: back-end on (threaded: "
                    << std::boolalpha << config.threaded << "): corrected path on "
                    << path_pub_.getTopic()
                    << (map_pub_ ? ", global map on " + map_pub_.getTopic() : std::string())
                    << (gps_sub_ ? ", GPS from " + gps_sub_.getTopic() : std::string()));
  }

  ~NodeBackendImpl() override { shutdown(); }

  void add(const core::ProcessOutput& output) override {
    backend_.add(output);  // restarts itself on a core reset among the health events
    for (const core::HealthEvent& event : output.health_events) {
      if (event.action == core::HealthAction::kReset) ++resets_;
    }
    if (!output.odometry.empty()) last_odometry_t_ = output.odometry.back().t;
  }
  void reset() override {
    backend_.reset();
    ++resets_;
  }
  Eigen::Isometry3d T_map_odom() const override { return backend_.T_map_odom(); }

  void setBaseImu(const Eigen::Isometry3d& T_base_imu) override {
    std::lock_guard<std::mutex> lock(mutex_);
    T_imu_base_ = T_base_imu.inverse();
  }

  std::vector<Eigen::Vector3f> globalMap(bool wait_idle) override {
    if (wait_idle) backend_.waitIdle();
    return backend_.globalMap();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) override;

  void shutdown() override {
    path_timer_.stop();
    map_timer_.stop();
    gps_sub_.shutdown();
    path_pub_.shutdown();
    map_pub_.shutdown();
  }

 private:
  void gpsCallback(const sensor_msgs::NavSatFix::ConstPtr& msg);
  void publishPath(const ros::SteadyTimerEvent& event);
  void publishGlobalMap(const ros::SteadyTimerEvent& event);
  /// Keyframes, optimisations and resets so far: the graph changed when this did.
  using Version = std::tuple<std::size_t, std::size_t, std::size_t>;
  Version version() const {
    const backend::BackendStats s = backend_.stats();
    return {s.keyframes, s.optimizations, resets_};
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  NodeConfig node_;
  InputConfig input_;
  backend::Backend backend_;  ///< thread-safe
  GpsAdapter gps_;            ///< GPS callback only
  std::atomic<std::size_t> resets_{0};
  std::atomic<double> last_odometry_t_{-1.0};
  mutable std::mutex mutex_;  ///< T_imu_base_, gps counters
  Eigen::Isometry3d T_imu_base_ = Eigen::Isometry3d::Identity();
  GpsCounters gps_counters_;
  std::optional<Version> path_version_;  ///< timer callbacks only
  std::optional<Version> map_version_;
  ros::Subscriber gps_sub_;
  ros::Publisher path_pub_;
  ros::Publisher map_pub_;
  ros::SteadyTimer path_timer_;
  ros::SteadyTimer map_timer_;
};

void NodeBackendImpl::gpsCallback(const sensor_msgs::NavSatFix::ConstPtr& msg) {
  const double receive_s = ros::Time::now().toSec();
  const bool receive = input_.time_source == "receive";
  const GpsResult result =
      gps_.convert(*msg, receive ? receive_s : std::numeric_limits<double>::quiet_NaN());
  const std::string& topic = gps_sub_.getTopic();
  std::lock_guard<std::mutex> lock(mutex_);
  ++gps_counters_.received;
  switch (result.status) {
    case GpsStatus::kNoFix:
      ++gps_counters_.no_fix;
      ROS_WARN_STREAM_THROTTLE(10.0, "pointwise_lio: GPS on "
                                         << topic
                                         << ": status NO_FIX, fixes ignored until the receiver "
                                            "has a fix");
      return;
    case GpsStatus::kRefused:
      ++gps_counters_.refused;
      gps_counters_.last_error = result.error;
      ROS_ERROR_STREAM_THROTTLE(
          5.0, "pointwise_lio: GPS fix on " << topic << " refused: " << result.error);
      return;
    case GpsStatus::kFix:
      break;
  }
  if (result.set_origin) {
    char text[96];
    std::snprintf(text, sizeof(text), "%.8f, %.8f, %.3f", gps_.origin().x(), gps_.origin().y(),
                  gps_.origin().z());
    gps_counters_.origin = text;
    ROS_INFO_STREAM("pointwise_lio: GPS on " << topic
                                             << ": local ENU origin at lat, lon, alt = " << text);
  }
  backend_.addGps(result.fix);  // held back by the back-end until odometry reaches its time
}

void NodeBackendImpl::publishPath(const ros::SteadyTimerEvent& /*event*/) {
  const Version version = this->version();
  if (version == path_version_) return;
  path_version_ = version;
  Eigen::Isometry3d T_imu_base;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    T_imu_base = T_imu_base_;
  }
  nav_msgs::Path path;
  path.header.frame_id = node_.map_frame;
  for (const backend::CorrectedPose& pose : backend_.keyframePoses()) {
    const Eigen::Isometry3d T_map_base = pose.T_map_imu * T_imu_base;
    const geometry_msgs::TransformStamped T =
        toTransformMsg(T_map_base, node_.map_frame, node_.base_frame, ros::Time(pose.t));
    geometry_msgs::PoseStamped stamped;
    stamped.header = T.header;
    stamped.pose.position.x = T.transform.translation.x;
    stamped.pose.position.y = T.transform.translation.y;
    stamped.pose.position.z = T.transform.translation.z;
    stamped.pose.orientation = T.transform.rotation;
    path.poses.push_back(stamped);
  }
  if (!path.poses.empty()) path.header.stamp = path.poses.back().header.stamp;
  path_pub_.publish(path);
}

void NodeBackendImpl::publishGlobalMap(const ros::SteadyTimerEvent& /*event*/) {
  if (map_pub_.getNumSubscribers() == 0) return;
  const Version version = this->version();
  if (version == map_version_) return;
  map_version_ = version;
  const double t = last_odometry_t_;
  map_pub_.publish(
      toCloudMsg(backend_.globalMap(), node_.map_frame, t > 0.0 ? ros::Time(t) : ros::Time::now()));
}

void NodeBackendImpl::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const backend::BackendStats s = backend_.stats();
  GpsCounters gps;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    gps = gps_counters_;
  }
  const bool gps_on = backend_.config().gps.enable;
  using diagnostic_msgs::DiagnosticStatus;
  if (gps_on && gps.received == 0) {
    status.summary(DiagnosticStatus::WARN, "no GPS fix on " + node_.gps_topic + " yet");
  } else if (gps_on && gps.refused > 0) {
    status.summary(DiagnosticStatus::WARN, "GPS fixes refused: " + gps.last_error);
  } else {
    status.summaryf(DiagnosticStatus::OK, "%zu keyframes, %zu loops", s.keyframes,
                    s.loops_accepted);
  }
  status.add("keyframes", s.keyframes);
  status.add("keyframe points", s.keyframe_points);
  status.add("loops accepted", s.loops_accepted);
  status.add("loop queries / ICP runs",
             std::to_string(s.loop.queries) + " / " + std::to_string(s.loop.icp_runs));
  status.add("loop candidates (radius / scan context)",
             std::to_string(s.loop.candidates_radius) + " / " +
                 std::to_string(s.loop.candidates_scan_context));
  status.add(
      "loops rejected (fitness / correction)",
      std::to_string(s.loop.rejected_fitness) + " / " + std::to_string(s.loop.rejected_correction));
  status.add("optimisations", s.optimizations);
  status.addf("last solve (ms)", "%.1f", s.last_solve_ms);
  status.add("last solve", std::to_string(s.last_solve_iterations) + " iterations, " +
                               (s.last_solve_converged ? "converged" : "not converged"));
  status.add("scans without a pose (skipped)", s.scans_without_pose);
  status.add("correction map -> odom", describeCorrection(backend_.T_map_odom()));
  status.add("back-end resets", resets_.load());
  if (!gps_on) {
    status.add("GPS", "off (backend/gps/enable: false)");
    return;
  }
  status.add("GPS topic", node_.gps_topic);
  status.add("GPS messages received", gps.received);
  status.add("GPS fixes used", s.gps_fixes_used);
  status.add("GPS fixes rejected (back-end)", s.gps_fixes_rejected);
  status.add("GPS fixes refused (message)", gps.refused);
  status.add("GPS messages without fix", gps.no_fix);
  status.add("last GPS error", gps.last_error);
  status.add("GPS ENU origin (lat, lon, alt)", gps.origin.empty() ? "none yet" : gps.origin);
  status.add("GPS aligned (map <- ENU)", s.gps_aligned ? "yes" : "not yet");
}

}  // namespace

std::unique_ptr<NodeBackend> makeNodeBackend(ros::NodeHandle nh, ros::NodeHandle pnh,
                                             const backend::BackendConfig& config,
                                             const NodeConfig& node, const InputConfig& input) {
  if (!config.enable) return nullptr;
  return std::make_unique<NodeBackendImpl>(std::move(nh), std::move(pnh), config, node, input);
}

}  // namespace pointwise_lio::ros1
