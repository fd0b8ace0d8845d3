// ROS-free output writers used by the offline runner and the node. Every writer is atomic: it
// writes a temporary file in the same directory, fsyncs it and renames it over the target, so a
// kill mid-write leaves either the old file or the complete new one. Errors throw
// std::runtime_error naming the path and the system error.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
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

/// The trajectory of a running node kept on disk instead of in memory (constant memory: the
/// 64 KiB write buffer). TUM lines go to an anonymous temporary file, created in `dir` and
/// unlinked at once, so nothing is left behind even after SIGKILL and the disk space (~80 B per
/// pose) is freed with the spool. copyTo() writes the lines so far to a path atomically.
/// add() / flush() are not thread-safe; copyTo() of a size taken after flush() may run in
/// another thread while add() goes on (it reads with pread below that size). Throws
/// std::runtime_error naming the path.
class TrajectorySpool {
 public:
  /// `dir` empty: $TMPDIR, else /tmp.
  explicit TrajectorySpool(const std::string& dir);
  ~TrajectorySpool();
  TrajectorySpool(const TrajectorySpool&) = delete;
  TrajectorySpool& operator=(const TrajectorySpool&) = delete;

  void add(const TumPose& pose);
  /// Writes the buffered lines; afterwards bytes() bytes of complete lines are on disk.
  void flush();
  std::size_t lines() const { return lines_; }
  std::uint64_t bytes() const { return bytes_; }  ///< written or buffered
  /// Copies the first `bytes` bytes (a value of bytes() taken after flush()) to `path`.
  void copyTo(const std::string& path, std::uint64_t bytes) const;
  const std::string& directory() const { return dir_; }

 private:
  std::string dir_;
  std::string buffer_;
  int fd_ = -1;
  std::size_t lines_ = 0;
  std::uint64_t bytes_ = 0;
};

/// Binary PCD v0.7, fields x y z float32, unorganised (WIDTH = n, HEIGHT = 1).
void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points);

/// Any text (stats.json, ...), atomically.
void writeTextFile(const std::string& path, const std::string& content);

/// Creates `dir` and its parents if missing; throws std::runtime_error on failure.
void makeDirectories(const std::string& dir);

}  // namespace pointwise_lio::ros1
