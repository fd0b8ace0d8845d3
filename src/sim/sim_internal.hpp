// Steps of simulate(), one file each.
#pragma once

#include "pointwise_lio/sim/lidar_model.hpp"
#include "pointwise_lio/sim/movers.hpp"
#include "pointwise_lio/sim/scene.hpp"
#include "pointwise_lio/sim/simulator.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "pointwise_lio/sim/random.hpp"

namespace pointwise_lio::sim::detail {

/// The large sparse "park" loop (scene_park.cpp).
Scene makePark();

/// Platform vibration of the body, one sample at a time (its own random stream).
struct ToneSpec;
class VibrationGenerator {
 public:
  VibrationGenerator(const VibrationModel& model, std::uint64_t seed, double dt);
  /// The vibration at trajectory time t (called once per sample, in time order) of a body
  /// moving at `speed_m_s` with `thrust_ratio` = |specific force| / g; body frame.
  void next(double t, double speed_m_s, double thrust_ratio, Eigen::Vector3d& gyro,
            Eigen::Vector3d& accel);

 private:
  static constexpr double kWander = 0.015;  ///< relative frequency wander of the tones
  struct Tone {
    double freq_hz = 0.0, phase = 0.0, wander_hz = 0.0, wander_phase = 0.0;
    bool moving = false;
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  };
  struct Shock {
    double start = 0.0;
    int cycles = 3;
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  };
  void addTone(const ToneSpec& spec, double gyro_rms, double accel_rms, bool moving);
  void addShocks(double t, double speed_ratio, double activity, Eigen::Vector3d& gyro,
                 Eigen::Vector3d& accel);
  VibrationModel model_;
  Random rng_;
  double dt_;
  bool rotor_ = false;
  double engine_gain_ = 0.0;
  Eigen::Vector3d gyro_axes_ = Eigen::Vector3d::Ones(), accel_axes_ = Eigen::Vector3d::Ones();
  std::vector<Tone> tones_;
  std::vector<Shock> shocks_;
  double shock_rate_hz_ = 0.0, shock_duration_s_ = 0.0;
  double shock_gyro_ = 0.0, shock_accel_ = 0.0;  ///< peak amplitude at the reference speed
  double next_shock_t_ = 0.0;
};

/// Running per-axis std of an error, reported as the rms over the axes.
class ErrorStats {
 public:
  void add(const Eigen::Vector3d& e) {
    sum_ += e;
    sum2_ += e.cwiseAbs2();
    ++n_;
  }
  double rmsStd() const;
  std::size_t count() const { return n_; }

 private:
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero(), sum2_ = Eigen::Vector3d::Zero();
  std::size_t n_ = 0;
};

/// The IMU's body pose: the trajectory moves the body, the IMU is turned by its mount.
struct ImuMount {
  Eigen::Quaterniond q_body_imu = Eigen::Quaterniond::Identity();
  void pose(const Trajectory& trajectory, double t, Eigen::Quaterniond& q_world_imu,
            Eigen::Vector3d& p_world_imu) const {
    trajectory.pose(t, q_world_imu, p_world_imu);
    q_world_imu = q_world_imu * q_body_imu;
  }
};

/// The IMU's mount and the model's draws (scale, misalignment, drift) for a configuration.
ImuTruth drawImuTruth(const SimConfig& config);

/// The ground truth and the IMU samples one at a time, in time order: mount, scale and
/// misalignment, vibration, bias (initial, walk, drift), white noise, clipping, units, jitter
/// and dropouts, with the same draws whether stored or streamed.
class ImuGenerator {
 public:
  ImuGenerator(const SimConfig& config, const Trajectory& trajectory);
  const Eigen::Vector3d& gyroBiasInitial() const { return gyro_bias_initial_; }
  const Eigen::Vector3d& accelBiasInitial() const { return accel_bias_initial_; }
  /// The draws, and the measured stds of the samples made so far.
  ImuTruth truth() const;
  std::int64_t count() const { return count_; }
  /// Trajectory time (s from the start) of the next pose; +inf after the last.
  double nextTime() const {
    return k_ < count_ ? k_ * dt_ : std::numeric_limits<double>::infinity();
  }
  /// The next pose and its sample; false after the last. `kept` false: the sample dropped out.
  bool next(GroundTruthPose& truth, core::ImuSample& sample, bool& kept);

 private:
  void addErrors(double t, const TrajectorySample& body, const Eigen::Vector3d& omega_imu,
                 const Eigen::Vector3d& f_imu, Eigen::Vector3d& gyro, Eigen::Vector3d& accel);
  const SimConfig& config_;
  const Trajectory& trajectory_;
  ImuTruth truth_;
  ImuErrorModel model_;
  Random rng_;
  VibrationGenerator vibration_;
  double dt_;
  std::int64_t count_;
  std::int64_t k_ = 0;
  Eigen::Vector3d gyro_bias_initial_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_initial_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_gyro_ = Eigen::Vector3d::Zero(), b_accel_ = Eigen::Vector3d::Zero();
  ErrorStats standing_gyro_, standing_accel_, moving_gyro_, moving_accel_;
  double last_stamp_ = -1e300;
};

/// GPS fixes one at a time, in time order (none unless config.gps.enable); outages skipped.
class GpsGenerator {
 public:
  GpsGenerator(const SimConfig& config, const Trajectory& trajectory);
  ~GpsGenerator();
  /// Absolute time (IMU clock) of the next epoch; +inf after the last.
  double nextTime() const {
    return k_ < count_ ? config_.start_time_s + k_ * dt_
                       : std::numeric_limits<double>::infinity();
  }
  /// The next epoch's fix; false after the last. `kept` false: inside an outage (no fix).
  bool next(GpsSample& fix, bool& kept);

 private:
  struct Geodetic;
  bool inOutage(double t);
  const SimConfig& config_;
  const Trajectory& trajectory_;
  ImuMount mount_;
  Random rng_;
  double dt_;
  std::int64_t count_;
  std::int64_t k_ = 0;
  double random_outage_end_ = -1.0;
  std::unique_ptr<Geodetic> geodetic_;
};

/// All GPS fixes into `out` (config.gps.enable).
void simulateGps(const SimConfig& config, const Trajectory& trajectory, Recording& out);

/// All IMU samples and the ground truth into `out`.
void simulateImu(const SimConfig& config, const Trajectory& trajectory, Recording& out);

/// The true T_imu_lidar (the model's placement and the IMU mount, or the configured one) and
/// the nominal one the user is given (off by the configured angle and distance).
void setExtrinsics(const SimConfig& config, const LidarSpec& spec, const ImuTruth& imu,
                   Recording& out);

/// The LiDAR model actually used and its per-beam draws (elevation, azimuth, range offset).
LidarTruth drawLidarTruth(const SimConfig& config, const LidarSpec& spec);

/// The direction a beam really fires in: the nominal one off by small elevation / azimuth
/// errors (rad).
Eigen::Vector3d trueBeamDirection(const Eigen::Vector3d& nominal, double d_elevation,
                                  double d_azimuth);

/// One simulated return before it is put on the nominal beam direction.
struct Return {
  double range = 0.0;
  float reflectivity = 0.0f;
  PointSource source = PointSource::kSurface;
};

/// What one ray returns: the static scene (foliage scattered), movers, clutter and outliers,
/// then range scale, beam offset, noise and dropouts. Draws in a fixed order per ray.
class ReturnModel {
 public:
  ReturnModel(const SimConfig& config, const Scene& scene, const LidarSpec& spec,
              const LidarTruth& truth);
  /// Ray in the world frame along the TRUE beam direction; `movers` may be null.
  std::optional<Return> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             int ring, const MoverFrames* movers, double t);

 private:
  static constexpr std::uint64_t kLidarNoiseStream = 2;
  static constexpr std::uint64_t kLidarFieldStream = 9;
  std::optional<Return> castStatic(const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction);
  void addClutter(std::optional<Return>& r);
  const Scene& scene_;
  const LidarSpec& spec_;
  const LidarTruth& truth_;
  Random noise_rng_, field_rng_;
  bool noisy_;
};

/// Called before each scan is handed on, with its sweep end in trajectory time.
using BeforeScan = std::function<void(double sweep_end_s)>;

/// LiDAR scans: every ray cast from the LiDAR pose at its own firing time (the true beam
/// direction and extrinsic; points reported on the nominal beam). Stored in `out`, or passed
/// to `sink` when it is set (after `before_scan`, when set).
void simulateLidar(const SimConfig& config, const Trajectory& trajectory, const Scene& scene,
                   const LidarModel& lidar, Recording& out, const ScanSink& sink,
                   const BeforeScan& before_scan = BeforeScan());

}  // namespace pointwise_lio::sim::detail
