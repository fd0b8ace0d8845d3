// Text of YAML values for the recording files: shortest round-tripping numbers, vectors,
// row-major rotations.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace pointwise_lio::sim::detail {

/// Shortest text that reads back as the same double; always a YAML 1.1 float (1.0, 1.0e-05).
std::string num(double v);
std::string vec(const Eigen::Vector3d& v);
std::string list(const std::vector<double>& values, double scale = 1.0);
/// Row-major 3x3 as a flat list of 9.
std::string matrixRowMajor(const Eigen::Matrix3d& R);
std::string quaternionXyzw(const Eigen::Quaterniond& q);

}  // namespace pointwise_lio::sim::detail
