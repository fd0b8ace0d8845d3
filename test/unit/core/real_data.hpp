// Locating and reading the real recordings under $PWLIO_REAL_DATA (default:
// <source dir>/../shared/data/real). Tests skip when they are absent.
#pragma once

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pointwise_lio::core::test {

inline std::string realDataDir() {
  if (const char* env = std::getenv("PWLIO_REAL_DATA")) return env;
  return std::string(PWLIO_SOURCE_DIR) + "/../shared/data/real";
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

}  // namespace pointwise_lio::core::test
