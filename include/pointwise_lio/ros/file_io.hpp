// ROS-free output writers used by the offline runner and the node. Every writer is atomic: it
// writes a temporary file in the same directory, fsyncs it and renames it over the target, so a
// kill mid-write leaves either the old file or the complete new one. Errors throw
// std::runtime_error naming the path and the system error.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pointwise_lio/core/pipeline.hpp"

namespace pointwise_lio::ros1 {

/// TUM trajectory: "t x y z qx qy qz qw" per line (IMU frame in world), 9 decimals for time.
void writeTum(const std::string& path, const std::vector<core::Odometry>& odometry);
/// One TUM line with its newline (for writers that accumulate text instead of poses).
std::string tumLine(const core::Odometry& odometry);

/// Binary PCD v0.7, fields x y z float32, unorganised (WIDTH = n, HEIGHT = 1).
void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points);

/// Any text (stats.json, ...), atomically.
void writeTextFile(const std::string& path, const std::string& content);

/// Creates `dir` and its parents if missing; throws std::runtime_error on failure.
void makeDirectories(const std::string& dir);

}  // namespace pointwise_lio::ros1
