// ParamTree: YAML files, `name=value` overrides and typed reads with errors that name the key.
#include "pointwise_lio/ros/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace pointwise_lio::ros1 {
namespace {

void flatten(const YAML::Node& node, const std::string& prefix, const std::string& origin,
             ParamTree& tree) {
  if (node.IsMap()) {
    for (const auto& item : node) {
      if (!item.first.IsScalar()) {
        throw ParamError("parameters from " + origin + ": key at line " +
                         std::to_string(item.first.Mark().line + 1) + " is not a name");
      }
      const std::string key = item.first.as<std::string>();
      flatten(item.second, prefix.empty() ? key : prefix + "/" + key, origin, tree);
    }
    return;
  }
  if (prefix.empty()) {
    if (node.IsNull()) return;  // an empty file
    throw ParamError("parameters from " + origin + ": expected a map of name: value at the top");
  }
  YAML::Emitter out;
  out << YAML::Flow << node;
  tree.setValue(prefix, out.c_str(), origin);
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t\r\n");
  return text.substr(begin, end - begin + 1);
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// Parses a stored value; the text was produced by the emitter or by --set.
YAML::Node parse(const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception&) {
    return YAML::Node(text);  // not YAML: keep the raw text as a string scalar
  }
}

}  // namespace

void ParamTree::mergeYamlFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ParamError("cannot read parameter file '" + path + "'");
  std::stringstream text;
  text << file.rdbuf();
  mergeYamlText(text.str(), path);
}

void ParamTree::mergeYamlText(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError("parameters from " + origin + ": YAML syntax error: " + e.what());
  }
  flatten(root, "", origin, *this);
}

void ParamTree::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || trim(assignment.substr(0, eq)).empty()) {
    throw ParamError("--set '" + assignment + "': expected name=value, e.g. imu/gyro_range=20");
  }
  const std::string value = trim(assignment.substr(eq + 1));
  YAML::Node node = parse(value);
  if (node.IsMap()) node = YAML::Node(value);  // "a: b" as a value is a string, not a section
  YAML::Emitter out;
  out << YAML::Flow << node;
  setValue(trim(assignment.substr(0, eq)), out.c_str(), "--set");
}

void ParamTree::setValue(const std::string& key, const std::string& yaml_value,
                         const std::string& origin) {
  std::string clean = key;
  while (!clean.empty() && clean.front() == '/') clean.erase(clean.begin());
  entries_[clean] = Entry{yaml_value, origin};
}

bool ParamTree::has(const std::string& key) const { return entries_.count(key) > 0; }

std::string ParamTree::origin(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? "" : it->second.origin;
}

const ParamTree::Entry* ParamTree::find(const std::string& key) {
  known_.insert(key);
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : &it->second;
}

namespace {

[[noreturn]] void typeError(const std::string& key, const std::string& yaml,
                            const std::string& origin, const char* expected) {
  throw ParamError("parameter '" + key + "' = " + yaml + " (from " + origin + "): expected " +
                   expected);
}

template <class T>
T scalarAs(const std::string& key, const std::string& yaml, const std::string& origin,
           const char* expected) {
  const YAML::Node node = parse(yaml);
  T out{};
  if (!node.IsScalar() || !YAML::convert<T>::decode(node, out)) {
    typeError(key, yaml, origin, expected);
  }
  return out;
}

}  // namespace

void ParamTree::read(const std::string& key, bool& value) {
  if (const Entry* e = find(key)) {
    value = scalarAs<bool>(key, e->yaml, e->origin, "a boolean (true or false)");
  }
}

void ParamTree::read(const std::string& key, int& value) {
  if (const Entry* e = find(key)) {
    value = scalarAs<int>(key, e->yaml, e->origin, "an integer");
  }
}

void ParamTree::read(const std::string& key, double& value) {
  if (const Entry* e = find(key)) {
    value = scalarAs<double>(key, e->yaml, e->origin, "a number");
  }
}

void ParamTree::read(const std::string& key, std::string& value) {
  if (const Entry* e = find(key)) {
    const YAML::Node node = parse(e->yaml);
    if (node.IsNull()) {
      value.clear();
    } else if (node.IsScalar()) {
      value = node.Scalar();
    } else {
      typeError(key, e->yaml, e->origin, "a string");
    }
  }
}

void ParamTree::read(const std::string& key, std::vector<double>& value) {
  const Entry* e = find(key);
  if (!e) return;
  const YAML::Node node = parse(e->yaml);
  if (node.IsNull()) {
    value.clear();
    return;
  }
  if (!node.IsSequence()) typeError(key, e->yaml, e->origin, "a list of numbers, e.g. [0, 0, 1]");
  std::vector<double> out;
  for (const auto& item : node) {
    double number = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, number)) {
      typeError(key, e->yaml, e->origin, "a list of numbers, e.g. [0, 0, 1]");
    }
    out.push_back(number);
  }
  value = out;
}

std::vector<std::string> ParamTree::unknownKeys() const {
  std::vector<std::string> unknown;
  for (const auto& [key, entry] : entries_) {
    if (!known_.count(key)) unknown.push_back(key);
  }
  return unknown;
}

void ParamTree::requireNoUnknownKeys() const {
  const auto unknown = unknownKeys();
  if (unknown.empty()) return;
  std::ostringstream msg;
  msg << "unknown parameter" << (unknown.size() > 1 ? "s" : "") << ":";
  for (const auto& key : unknown) {
    msg << " '" << key << "' (from " << entries_.at(key).origin << ")";
    std::string best;
    std::size_t best_distance = std::max<std::size_t>(3, key.size() / 3) + 1;
    for (const auto& candidate : known_) {
      const std::size_t d = editDistance(key, candidate);
      if (d < best_distance) best = candidate, best_distance = d;
    }
    if (!best.empty()) msg << ", did you mean '" << best << "'?";
    msg << ";";
  }
  std::string text = msg.str();
  text.pop_back();
  throw ParamError(text);
}

std::string formatValue(bool value) { return value ? "true" : "false"; }
std::string formatValue(int value) { return std::to_string(value); }

std::string formatValue(double value) {
  std::ostringstream out;
  out << std::setprecision(10) << value;
  return out.str();
}

std::string formatValue(const std::string& value) { return value.empty() ? "\"\"" : value; }

std::string formatValue(const std::vector<double>& value) {
  std::string out = "[";
  for (std::size_t i = 0; i < value.size(); ++i) {
    out += (i ? ", " : "") + formatValue(value[i]);
  }
  return out + "]";
}

std::string formatParams(const std::vector<ParamEntry>& entries, const ParamTree* tree) {
  std::size_t width = 0;
  for (const auto& e : entries) width = std::max(width, e.name.size());
  std::ostringstream out;
  for (const auto& e : entries) {
    out << "  " << std::left << std::setw(static_cast<int>(width)) << e.name << " = " << e.value;
    if (!e.unit.empty()) out << " " << e.unit;
    out << "  # " << e.doc;
    if (tree && tree->has(e.name)) out << " [" << tree->origin(e.name) << "]";
    out << "\n";
  }
  return out.str();
}

std::string formatParamsMarkdown(const std::vector<ParamEntry>& entries) {
  std::ostringstream out;
  out << "| parameter | default | unit | meaning |\n|---|---|---|---|\n";
  for (const auto& e : entries) {
    out << "| `" << e.name << "` | `" << e.value << "` | " << e.unit << " | " << e.doc << " |\n";
  }
  return out.str();
}

}  // namespace pointwise_lio::ros1
