// Nodelet plugin "pointwise_lio/LioNodelet": the same LioNode the standalone node runs.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "pointwise_lio/ros/lio_node.hpp"

namespace pointwise_lio::ros1 {

class LioNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    node_ = std::make_unique<LioNode>(getNodeHandle(), getPrivateNodeHandle());
  }
  std::unique_ptr<LioNode> node_;
};

}  // namespace pointwise_lio::ros1

PLUGINLIB_EXPORT_CLASS(pointwise_lio::ros1::LioNodelet, nodelet::Nodelet)
