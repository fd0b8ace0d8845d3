// Simulated recordings of the bag regression cases, written by the `simulate` executable (the
// program behind scripts/simulate) and cached in the build tree: one folder per case and seed,
// named <case>_s<seed>_<key>, where the key hashes the simulate options, the seed and the bytes
// of the simulator's executable and libraries, so that a changed simulator writes new
// recordings instead of scoring old ones. Older folders of the same case and seed are removed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bag_cases.hpp"

namespace pointwise_lio::regression {

class RecordingCache {
 public:
  /// `root`: cache folder; `simulate`: the executable; `version_files`: the files whose bytes
  /// make the simulator's version (the executable and its libraries).
  RecordingCache(std::string root, std::string simulate, std::vector<std::string> version_files);

  /// The cache of this build: $PWLIO_BAG_CACHE, else the build tree's regression_bags folder.
  static RecordingCache forThisBuild();

  /// Folder holding data.bag, ground_truth.tum, meta.yaml and pointwise_lio.yaml of `c` at
  /// `seed`, simulated now when not cached (~10 s per 20 s of data). Throws with the end of
  /// simulate's output when it fails.
  std::string recording(const SimulatedCase& c, int seed) const;

  /// Whether `simulate --help` lists `option` (e.g. a layout flag added later).
  bool simulateHas(const std::string& option) const;

  const std::string& root() const { return root_; }

 private:
  std::string key(const SimulatedCase& c, int seed) const;

  std::string root_;
  std::string simulate_;
  std::uint64_t version_hash_ = 0;
};

/// Runs `argv` (argv[0] an executable path, no shell) with stdout and stderr into `log_path`;
/// returns its exit status (-1 when it could not start or died of a signal).
int runProgram(const std::vector<std::string>& argv, const std::string& log_path);

/// FNV-1a 64 of `bytes`, continuing from `hash`.
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t hash = 14695981039346656037ull);

}  // namespace pointwise_lio::regression
