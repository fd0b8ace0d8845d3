// YAML value text for the recording files.
#include "yaml_text.hpp"

#include <cmath>
#include <cstdio>

namespace pointwise_lio::sim::detail {

std::string num(double v) {
  if (v == 0.0) v = 0.0;  // no "-0.0"
  char buffer[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
    if (std::stod(buffer) == v) break;
  }
  // YAML 1.1 (PyYAML, rosparam) reads a float only with a '.': 1e-05 -> 1.0e-05, 2 -> 2.0.
  std::string s(buffer);
  if (s.find_first_of(".ni") != std::string::npos) return s;
  const size_t e = s.find('e');
  return e == std::string::npos ? s + ".0" : s.insert(e, ".0");
}

std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

std::string list(const std::vector<double>& values, double scale) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + num(values[i] * scale);
  return s + "]";
}

std::string matrixRowMajor(const Eigen::Matrix3d& R) {
  std::string s = "[";
  for (int i = 0; i < 9; ++i) {
    double v = R(i / 3, i % 3);
    if (std::abs(v) < 1e-15) v = 0.0;
    s += num(v) + (i < 8 ? ", " : "]");
  }
  return s;
}

std::string quaternionXyzw(const Eigen::Quaterniond& q) {
  return "[" + num(q.x()) + ", " + num(q.y()) + ", " + num(q.z()) + ", " + num(q.w()) + "]";
}

}  // namespace pointwise_lio::sim::detail
