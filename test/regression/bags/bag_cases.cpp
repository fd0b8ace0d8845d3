#include "bag_cases.hpp"

#include <yaml-cpp/yaml.h>

#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pointwise_lio::regression {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(bagCasesPath() + ": " + where + ": " + what);
}

std::string text(const YAML::Node& node, const char* key, const std::string& where,
                 bool required = true) {
  const YAML::Node item = node[key];
  if (!item) {
    if (required) fail(where, std::string("missing '") + key + "'");
    return "";
  }
  if (!item.IsScalar()) fail(where, std::string("'") + key + "' must be a string");
  return item.as<std::string>();
}

std::vector<std::string> texts(const YAML::Node& node, const char* key, const std::string& where) {
  std::vector<std::string> out;
  const YAML::Node item = node[key];
  if (!item) return out;
  if (!item.IsSequence()) fail(where, std::string("'") + key + "' must be a list");
  for (const YAML::Node& entry : item) out.push_back(entry.as<std::string>());
  return out;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string word; in >> word;) out.push_back(word);
  return out;
}

void checkName(const std::string& name, const std::string& where, std::set<std::string>& seen) {
  if (!std::regex_match(name, std::regex("[a-z0-9_]+"))) {
    fail(where, "name '" + name + "' must match [a-z0-9_]+ (it names a gtest)");
  }
  if (!seen.insert(name).second) fail(where, "name '" + name + "' used twice");
}

SimulatedCase simulatedCase(const YAML::Node& node, std::size_t index, std::set<std::string>& seen) {
  const std::string where = "simulated[" + std::to_string(index) + "]";
  SimulatedCase c;
  c.name = text(node, "name", where);
  checkName(c.name, where, seen);
  const std::string at = where + " (" + c.name + ")";
  c.setup = text(node, "setup", at);
  c.simulate = words(text(node, "simulate", at));
  for (const std::string& w : c.simulate) {
    if (w == "--seed" || w == "--output") fail(at, "'simulate' must not set " + w);
  }
  const YAML::Node seeds = node["seeds"];
  if (!seeds || !seeds.IsSequence() || seeds.size() == 0) fail(at, "'seeds' must be a list");
  for (const YAML::Node& s : seeds) c.seeds.push_back(s.as<int>());
  c.set = texts(node, "set", at);
  c.requires_option = text(node, "requires_option", at, false);
  c.about = text(node, "about", at, false);
  return c;
}

RealCase realCase(const YAML::Node& node, std::size_t index, std::set<std::string>& seen) {
  const std::string where = "real[" + std::to_string(index) + "]";
  RealCase c;
  c.name = text(node, "name", where);
  checkName(c.name, where, seen);
  const std::string at = where + " (" + c.name + ")";
  c.clip = text(node, "clip", at);
  c.setup = text(node, "setup", at);
  c.set = texts(node, "set", at);
  c.about = text(node, "about", at, false);
  return c;
}

}  // namespace

std::string sourceDir() { return PWLIO_SOURCE_DIR; }

std::string bagCasesPath() { return sourceDir() + "/test/regression/bag_cases.yaml"; }

std::string setupConfigPath(const std::string& setup) {
  return sourceDir() + "/config/" + setup + ".yaml";
}

BagCases loadBagCases(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  BagCases cases;
  std::set<std::string> seen;
  const YAML::Node simulated = root["simulated"];
  for (std::size_t i = 0; simulated && i < simulated.size(); ++i) {
    cases.simulated.push_back(simulatedCase(simulated[i], i, seen));
  }
  const YAML::Node real = root["real"];
  for (std::size_t i = 0; real && i < real.size(); ++i) {
    cases.real.push_back(realCase(real[i], i, seen));
  }
  if (const YAML::Node live = root["live"]) {
    cases.live_case = text(live, "case", "live");
    cases.live_seed = live["seed"] ? live["seed"].as<int>() : 1;
    bool found = false;
    for (const SimulatedCase& c : cases.simulated) found = found || c.name == cases.live_case;
    if (!found) fail("live", "case '" + cases.live_case + "' is not a simulated case");
  }
  return cases;
}

}  // namespace pointwise_lio::regression
