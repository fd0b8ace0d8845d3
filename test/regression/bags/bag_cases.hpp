// The cases of the bag regression suite, read from test/regression/bag_cases.yaml: simulated
// recordings (scripts/simulate options, seeds, the shipped setup they run with) and the real
// clips of the shared data folder. docs/REGRESSION.md describes the suite.
#pragma once

#include <string>
#include <vector>

namespace pointwise_lio::regression {

struct SimulatedCase {
  std::string name;                  ///< [a-z0-9_]+, the test's name
  std::string setup;                 ///< config/<setup>.yaml
  std::vector<std::string> simulate; ///< scripts/simulate options, without --seed / --output
  std::vector<int> seeds;            ///< one recording per seed
  std::vector<std::string> set;      ///< extra `--set name=value` overrides (rarely needed)
  /// A simulate option the case needs; when `simulate --help` does not list it, the case is
  /// skipped with a message naming it (the layout is not simulated yet).
  std::string requires_option;
  std::string about;                 ///< one line: what the case covers
};

struct RealCase {
  std::string name;
  std::string clip;                  ///< path under data/real of the shared folder
  std::string setup;                 ///< config/<setup>.yaml
  std::vector<std::string> set;      ///< `--set` overrides: the clip's topics, clock, ...
  std::string about;
};

struct BagCases {
  std::vector<SimulatedCase> simulated;
  std::vector<RealCase> real;
  std::string live_case;             ///< the simulated case also replayed live (rostest)
  int live_seed = 1;
};

/// Reads bag_cases.yaml; throws std::runtime_error naming the file, the case and the field.
BagCases loadBagCases(const std::string& path);

/// The committed case list: <source>/test/regression/bag_cases.yaml.
std::string bagCasesPath();

/// Source tree root (PWLIO_SOURCE_DIR) and config/<setup>.yaml in it.
std::string sourceDir();
std::string setupConfigPath(const std::string& setup);

}  // namespace pointwise_lio::regression
