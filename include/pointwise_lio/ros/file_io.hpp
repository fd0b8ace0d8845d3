// ROS-free output writers used by the offline runner and the node. Every writer is atomic: it
// writes a temporary file in the same directory, fsyncs it and renames it over the target, so a
// kill mid-write leaves either the old file or the complete new one. Errors throw
// std::runtime_error naming the path and the system error.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "pointwise_lio/core/pipeline.hpp"

namespace pointwise_lio::ros1 {

/// What one TUM line needs, 64 bytes (a core::Odometry is ~700): time, position and unit
/// quaternion of the IMU frame in the world frame. For keeping a long trajectory in memory.
struct TumPose {
  double t = 0.0;                                 ///< s
  double x = 0.0, y = 0.0, z = 0.0;               ///< p_world_imu, m
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;  ///< q_world_imu, normalised
};
TumPose toTumPose(const core::Odometry& odometry);

/// TUM trajectory: "t x y z qx qy qz qw" per line (IMU frame in world), 9 decimals for time.
void writeTum(const std::string& path, const std::vector<core::Odometry>& odometry);
void writeTum(const std::string& path, const std::vector<TumPose>& poses);
/// One TUM line with its newline (for writers that accumulate text instead of poses).
std::string tumLine(const core::Odometry& odometry);
std::string tumLine(const TumPose& pose);

/// A TUM file written line by line while a run goes on, so that the trajectory never has to be
/// held in memory. Lines go to a temporary file next to `path` (buffered, 64 KiB); commit()
/// fsyncs it and renames it over `path`. Destroying the writer without commit() (an exception,
/// a failed run) deletes the temporary file, so `path` is always the previous complete file or
/// the new complete one, never a torn one. Not copyable. Throws std::runtime_error.
class TumStreamWriter {
 public:
  explicit TumStreamWriter(const std::string& path);
  ~TumStreamWriter();
  TumStreamWriter(const TumStreamWriter&) = delete;
  TumStreamWriter& operator=(const TumStreamWriter&) = delete;

  void add(const core::Odometry& odometry);  ///< appends tumLine(odometry)
  void commit();                             ///< publishes the file; later add() throws
  std::size_t lines() const { return lines_; }
  const std::string& temporaryPath() const { return tmp_path_; }

 private:
  void flushBuffer();
  std::string path_;
  std::string tmp_path_;
  std::string buffer_;
  int fd_ = -1;
  std::size_t lines_ = 0;
};

/// Binary PCD v0.7, fields x y z float32, unorganised (WIDTH = n, HEIGHT = 1).
void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points);

/// Any text (stats.json, ...), atomically.
void writeTextFile(const std::string& path, const std::string& content);

/// Creates `dir` and its parents if missing; throws std::runtime_error on failure.
void makeDirectories(const std::string& dir);

}  // namespace pointwise_lio::ros1
