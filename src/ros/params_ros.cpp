// The ROS parameter server as a ParamTree source: one getParam() of the node's namespace returns
// an XmlRpc struct, flattened into "a/b" keys exactly like a YAML file.
#include <ros/node_handle.h>
#include <yaml-cpp/yaml.h>

#include <sstream>

#include "pointwise_lio/ros/params.hpp"

namespace pointwise_lio::ros1 {
namespace {

void emit(YAML::Emitter& out, XmlRpc::XmlRpcValue& value, const std::string& key) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      out << static_cast<bool>(value);
      return;
    case XmlRpc::XmlRpcValue::TypeInt:
      out << static_cast<int>(value);
      return;
    case XmlRpc::XmlRpcValue::TypeDouble:
      out << static_cast<double>(value);
      return;
    case XmlRpc::XmlRpcValue::TypeString:
      out << static_cast<std::string>(value);
      return;
    case XmlRpc::XmlRpcValue::TypeArray:
      out << YAML::BeginSeq;
      for (int i = 0; i < value.size(); ++i) emit(out, value[i], key);
      out << YAML::EndSeq;
      return;
    default:
      throw ParamError("parameter '" + key + "' (rosparam): unsupported XmlRpc type " +
                       std::to_string(static_cast<int>(value.getType())));
  }
}

}  // namespace

void mergeXmlRpc(ParamTree& tree, const XmlRpc::XmlRpcValue& value, const std::string& origin,
                 const std::string& prefix) {
  XmlRpc::XmlRpcValue copy = value;  // XmlRpc's accessors are non-const
  if (copy.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto& item : copy) {
      const std::string key = prefix.empty() ? item.first : prefix + "/" + item.first;
      mergeXmlRpc(tree, item.second, origin, key);
    }
    return;
  }
  if (prefix.empty()) return;  // not a namespace: nothing to merge
  YAML::Emitter out;
  out << YAML::Flow;
  emit(out, copy, prefix);
  tree.setValue(prefix, out.c_str(), origin);
}

ParamTree paramTreeFromNodeHandle(const ros::NodeHandle& nh) {
  ParamTree tree;
  XmlRpc::XmlRpcValue value;
  if (nh.getParam(nh.getNamespace(), value)) {
    mergeXmlRpc(tree, value, "rosparam " + nh.getNamespace());
  }
  return tree;
}

}  // namespace pointwise_lio::ros1
