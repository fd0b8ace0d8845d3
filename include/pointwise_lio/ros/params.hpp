// Parameter machinery shared by the node and the offline runner: one mechanism for every
// source. YAML files (merged in order, later wins), `name=value` overrides and the ROS parameter
// server all become one flat ParamTree ("imu/gyro_range" -> value); any config struct with a
// visit() (see core/config.hpp) is then filled from it by LoadVisitor, and listed for the
// start-up log by listParams(). A key nobody read is an error naming it (a typo must not pass
// silently); a value of the wrong type is an error naming the parameter and the expected type.
#pragma once

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ros {
class NodeHandle;
}
namespace XmlRpc {
class XmlRpcValue;
}

namespace pointwise_lio::ros1 {

/// Unknown key, type error, unreadable file: what() names the parameter and where it came from.
class ParamError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Flat parameter tree: "section/name" -> value (kept as YAML text), with its origin.
class ParamTree {
 public:
  /// Merges a YAML file (nested maps become "a/b" keys; sequences are values). Later wins.
  void mergeYamlFile(const std::string& path);
  /// Same for YAML text; origin names it in messages ("--set", a file name, "rosparam").
  void mergeYamlText(const std::string& text, const std::string& origin);
  /// Applies "imu/gyro_range=20" or "lidar/extrinsic_translation=[0,0,0.1]".
  void set(const std::string& assignment);
  /// Sets one key to a YAML value text ("20", "[0, 0, 0.1]", "auto").
  void setValue(const std::string& key, const std::string& yaml_value, const std::string& origin);

  bool has(const std::string& key) const;
  std::string origin(const std::string& key) const;  ///< "" when absent

  // Typed reads: leave `value` unchanged when the key is absent; throw ParamError naming the key
  // and the expected type when the value does not convert. Each read marks the key as known.
  void read(const std::string& key, bool& value);
  void read(const std::string& key, int& value);
  void read(const std::string& key, double& value);
  void read(const std::string& key, std::string& value);
  void read(const std::string& key, std::vector<double>& value);

  /// Keys present in the tree that no read() asked for.
  std::vector<std::string> unknownKeys() const;
  /// Throws ParamError listing every unknown key, its origin and the nearest known name.
  void requireNoUnknownKeys() const;

 private:
  struct Entry {
    std::string yaml;
    std::string origin;
  };
  const Entry* find(const std::string& key);
  std::map<std::string, Entry> entries_;
  std::set<std::string> known_;  // every key any read() asked for
};

/// Builds a ParamTree from every parameter under nh's namespace (nested namespaces become
/// "a/b" keys), origin "rosparam <namespace>". Needs a master. In src/ros/params_ros.cpp.
ParamTree paramTreeFromNodeHandle(const ros::NodeHandle& nh);
/// Merges an XmlRpc struct (what getParam(namespace) returns) into `tree`; no master needed.
void mergeXmlRpc(ParamTree& tree, const XmlRpc::XmlRpcValue& value, const std::string& origin,
                 const std::string& prefix = "");

/// Fills any visit()-able struct from a ParamTree (or any source with the same read()s).
template <class Source>
class LoadVisitor {
 public:
  explicit LoadVisitor(Source& source, std::string prefix = "")
      : source_(source), prefix_(std::move(prefix)) {}
  template <class T>
  void operator()(const char* name, T& value, const char* /*unit*/, const char* /*doc*/) {
    source_.read(prefix_ + name, value);
  }
  template <class Sub>
  void section(const char* name, Sub& sub) {
    LoadVisitor child(source_, prefix_ + name + "/");
    sub.visit(child);
  }

 private:
  Source& source_;
  std::string prefix_;
};

/// Loads `config` from `tree` (no unknown-key check: call tree.requireNoUnknownKeys() after
/// every struct sharing the tree has been loaded).
template <class Config>
void loadParams(ParamTree& tree, Config& config, const std::string& prefix = "") {
  LoadVisitor<ParamTree> visitor(tree, prefix);
  config.visit(visitor);
}

/// One resolved parameter for the start-up log.
struct ParamEntry {
  std::string name;   ///< "imu/gyro_range"
  std::string value;  ///< "35", "[0, 0, 0.1]", "auto"
  std::string unit;
  std::string doc;
};

std::string formatValue(bool value);
std::string formatValue(int value);
std::string formatValue(double value);
std::string formatValue(const std::string& value);
std::string formatValue(const std::vector<double>& value);

class ListVisitor {
 public:
  explicit ListVisitor(std::vector<ParamEntry>& out, std::string prefix = "")
      : out_(out), prefix_(std::move(prefix)) {}
  template <class T>
  void operator()(const char* name, T& value, const char* unit, const char* doc) {
    out_.push_back({prefix_ + name, formatValue(value), unit, doc});
  }
  template <class Sub>
  void section(const char* name, Sub& sub) {
    ListVisitor child(out_, prefix_ + name + "/");
    sub.visit(child);
  }

 private:
  std::vector<ParamEntry>& out_;
  std::string prefix_;
};

/// Every parameter of `config` with its resolved value, in visit() order.
template <class Config>
std::vector<ParamEntry> listParams(Config config, const std::string& prefix = "") {
  std::vector<ParamEntry> entries;
  ListVisitor visitor(entries, prefix);
  config.visit(visitor);
  return entries;
}

/// Multi-line "name = value unit  # doc [origin]" text; origin from `tree` when given.
std::string formatParams(const std::vector<ParamEntry>& entries, const ParamTree* tree = nullptr);
/// Markdown table | parameter | value | unit | meaning |.
std::string formatParamsMarkdown(const std::vector<ParamEntry>& entries);

}  // namespace pointwise_lio::ros1
