// The real recordings of the shared data folder (../shared/data/real, its README describes them),
// found from a checkout in any place, and what a test does when a clip is missing: skip on a
// developer's machine, fail in CI (CI=true), so that CI never passes without the real data.
//
// Where the folder is looked for, in this order:
//   1. <checkout>/../shared/data/real, <checkout> the real path of this source tree (the catkin
//      workspace links to it, so the link is resolved first);
//   2. $PWLIO_SHARED/data/real (PWLIO_SHARED: the shared folder, e.g. /work/shared);
//   3. $PWLIO_REAL_DATA (the data/real folder itself; the older name, still read).
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pointwise_lio::test {

/// True when the environment says this is a CI run (CI set to anything but "", "0", "false").
inline bool runningInCi() {
  const char* ci = std::getenv("CI");
  if (ci == nullptr) return false;
  const std::string value = ci;
  return !value.empty() && value != "0" && value != "false";
}

struct RealDataLookup {
  std::string dir;                  ///< the data/real folder found, "" when none
  std::vector<std::string> tried;   ///< every place looked at, in order
};

inline RealDataLookup findRealData() {
  namespace fs = std::filesystem;
  RealDataLookup lookup;
  std::error_code error;
  const fs::path checkout = fs::weakly_canonical(fs::path(PWLIO_SOURCE_DIR), error);
  std::vector<std::string> candidates = {(checkout.parent_path() / "shared/data/real").string()};
  const char* shared = std::getenv("PWLIO_SHARED");
  candidates.push_back(shared && *shared ? (fs::path(shared) / "data/real").string()
                                         : "$PWLIO_SHARED/data/real (PWLIO_SHARED not set)");
  if (const char* real = std::getenv("PWLIO_REAL_DATA"); real && *real) {
    candidates.push_back(real);
  }
  for (const std::string& candidate : candidates) {
    lookup.tried.push_back(candidate);
    if (candidate.front() != '$' && fs::is_directory(candidate, error)) {
      lookup.dir = candidate;
      break;
    }
  }
  return lookup;
}

/// The data/real folder, or "" when none of the places has it.
inline std::string realDataDir() { return findRealData().dir; }

/// Path of a clip relative to data/real (e.g. "ouster/os0_32_1scan.bag") when it exists, else "".
inline std::string realClip(const std::string& relative) {
  const std::string dir = realDataDir();
  if (dir.empty()) return "";
  const std::string path = dir + "/" + relative;
  std::error_code error;
  return std::filesystem::exists(path, error) ? path : "";
}

/// Why a clip is missing: where it was looked for and how to provide it.
inline std::string missingClipMessage(const std::string& relative) {
  const RealDataLookup lookup = findRealData();
  std::ostringstream text;
  text << "real clip " << relative << " not found";
  if (lookup.dir.empty()) {
    text << " (no data/real folder in ";
    for (std::size_t i = 0; i < lookup.tried.size(); ++i) {
      text << (i ? ", " : "") << lookup.tried[i];
    }
    text << ")";
  } else {
    text << " in " << lookup.dir;
  }
  text << ". Put the shared folder beside the checkout or set PWLIO_SHARED to it";
  return text.str();
}

/// Numeric rows of a CSV file, header lines (starting with '#' or a letter) skipped.
inline std::vector<std::vector<double>> readCsv(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) {
      continue;
    }
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace pointwise_lio::test

/// Declares `const std::string var` = the path of the real clip `relative` (under data/real), or
/// ends the test: a failure in CI, a skip elsewhere, both with missingClipMessage(). For TEST
/// bodies and other functions returning void.
#define PWLIO_REQUIRE_REAL_CLIP(var, relative)                                      \
  const std::string var = ::pointwise_lio::test::realClip(relative);                \
  if (var.empty()) {                                                                \
    if (::pointwise_lio::test::runningInCi()) {                                     \
      FAIL() << ::pointwise_lio::test::missingClipMessage(relative) << " (CI=true)"; \
    }                                                                               \
    GTEST_SKIP() << ::pointwise_lio::test::missingClipMessage(relative);            \
  }
