// Brute-force k-nearest reference for the k-d tree tests.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace pointwise_lio::core::test {

/// Every squared distance within the bound (the same float expression as the tree's), sorted,
/// the first k.
inline std::vector<float> bruteKnn(const std::vector<Eigen::Vector3f>& cloud,
                                   const Eigen::Vector3f& q, int k, float max_d) {
  std::vector<float> d2;
  for (const auto& p : cloud) {
    const float d = (p - q).squaredNorm();
    if (d <= max_d * max_d) d2.push_back(d);
  }
  std::sort(d2.begin(), d2.end());
  if (d2.size() > static_cast<std::size_t>(k)) d2.resize(k);
  return d2;
}

}  // namespace pointwise_lio::core::test
