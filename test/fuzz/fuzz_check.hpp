// Invariants every adapter result must satisfy, whatever the input: a refused message says
// why; an accepted one holds only finite points inside the range limits, with finite times,
// and its counters add up. A violation aborts, so libFuzzer records the input as a crash.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"

namespace pointwise_lio::fuzz {

/// PWLIO_FUZZ_SKIP_KNOWN=1 (scripts/fuzz --skip-known): the findings still open in
/// docs/SANITIZERS.md are not reported, so a run can measure everything else. Off by default.
inline bool skipKnown() {
  static const bool skip = std::getenv("PWLIO_FUZZ_SKIP_KNOWN") != nullptr;
  return skip;
}

[[noreturn]] inline void fail(const char* what, const ros1::CloudResult& r) {
  std::fprintf(stderr, "fuzz invariant violated: %s (ok=%d, error='%s', points_in=%zu, kept=%zu)\n",
               what, r.ok, r.error.c_str(), r.points_in, r.scan.points.size());
  std::abort();
}

/// PWLIO_FUZZ_PRINT=1: one line per result (to check what the seeds exercise).
inline void printResult(const ros1::CloudResult& r) {
  static const bool print = std::getenv("PWLIO_FUZZ_PRINT") != nullptr;
  if (!print) return;
  std::fprintf(stderr, "result: ok=%d kept=%zu/%zu %s%s\n", r.ok, r.scan.points.size(),
               r.points_in, r.ok ? r.decision.summary().c_str() : "error: ", r.error.c_str());
}

inline void checkResult(const ros1::CloudResult& r, const AdapterSetup& setup) {
  printResult(r);
  if (!r.ok) {
    if (r.error.empty()) fail("refused without an error message", r);
    if (!r.scan.points.empty()) fail("refused but returned points", r);
    return;
  }
  if (!std::isfinite(r.scan.stamp)) fail("non-finite scan stamp", r);
  const std::size_t accounted =
      r.scan.points.size() + r.dropped_invalid + r.dropped_range + r.dropped_body;
  if (accounted != r.points_in) fail("kept + dropped != points_in", r);
  for (const auto& p : r.scan.points) {
    if (!p.p_lidar.allFinite()) fail("non-finite point", r);
    if (!std::isfinite(p.t)) fail("non-finite point time", r);
    if (!std::isfinite(p.intensity)) fail("non-finite intensity (F3, fixed)", r);
    const double range = p.p_lidar.norm();
    if (range < setup.min_range_m || range > setup.max_range_m) fail("point outside range", r);
  }
  if (r.decision.layout.empty()) fail("accepted without a layout description", r);
  if (r.decision.summary().empty()) fail("empty decision summary", r);
}

/// Two results of the same message through different paths must agree.
inline void checkSame(const ros1::CloudResult& a, const ros1::CloudResult& b) {
  if (a.ok != b.ok || a.scan.points.size() != b.scan.points.size()) {
    std::fprintf(stderr, "paths disagree: ok %d/%d, points %zu/%zu, errors '%s' / '%s'\n", a.ok,
                 b.ok, a.scan.points.size(), b.scan.points.size(), a.error.c_str(),
                 b.error.c_str());
    std::abort();
  }
  for (std::size_t i = 0; i < a.scan.points.size(); ++i) {
    const auto& p = a.scan.points[i];
    const auto& q = b.scan.points[i];
    if (p.p_lidar != q.p_lidar || p.t != q.t) {
      std::fprintf(stderr, "paths disagree at point %zu\n", i);
      std::abort();
    }
  }
}

}  // namespace pointwise_lio::fuzz
