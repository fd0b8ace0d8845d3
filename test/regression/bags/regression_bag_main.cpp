// regression_bag: the recording of one bag regression case, from the build tree's cache
// (simulated first when missing), linked into a folder with the user's configuration:
//   regression_bag --case NAME [--seed N] --link DIR
//   regression_bag --live --link DIR        the case and seed bag_cases.yaml names under `live`
// DIR gets data.bag, ground_truth.tum, meta.yaml (links into the cache), user.yaml (the keys a
// user knows, case_run.hpp), setup.yaml (a link to config/<setup>.yaml) and case.txt.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "case_run.hpp"

namespace {

namespace fs = std::filesystem;
namespace reg = pointwise_lio::regression;

void link(const fs::path& target, const fs::path& where) {
  std::error_code error;
  fs::remove(where, error);
  fs::create_symlink(target, where);
}

int run(int argc, char** argv) {
  std::string name, dir;
  int seed = -1;
  bool live = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--case" && i + 1 < argc) name = argv[++i];
    else if (arg == "--seed" && i + 1 < argc) seed = std::stoi(argv[++i]);
    else if (arg == "--link" && i + 1 < argc) dir = argv[++i];
    else if (arg == "--live") live = true;
    else throw std::invalid_argument("usage: regression_bag (--case NAME [--seed N] | --live) --link DIR");
  }
  const reg::BagCases cases = reg::loadBagCases(reg::bagCasesPath());
  if (live) name = cases.live_case, seed = seed < 0 ? cases.live_seed : seed;
  const reg::SimulatedCase* found = nullptr;
  for (const reg::SimulatedCase& c : cases.simulated) found = c.name == name ? &c : found;
  if (!found || dir.empty()) throw std::invalid_argument("unknown case '" + name + "' or no --link");
  if (seed < 0) seed = found->seeds.front();
  const std::string recording = reg::RecordingCache::forThisBuild().recording(*found, seed);
  fs::create_directories(dir);
  for (const char* file : {"data.bag", "ground_truth.tum", "meta.yaml"}) {
    link(fs::path(recording) / file, fs::path(dir) / file);
  }
  link(reg::setupConfigPath(found->setup), fs::path(dir) / "setup.yaml");
  reg::writeUserConfig(recording + "/pointwise_lio.yaml", dir + "/user.yaml");
  std::ofstream(dir + "/case.txt") << found->name << " seed " << seed << "\n";
  std::printf("regression_bag: %s seed %d -> %s (recording %s)\n", found->name.c_str(), seed,
              dir.c_str(), recording.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "regression_bag: error: %s\n", e.what());
    return 2;
  }
}
