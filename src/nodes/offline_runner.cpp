// run_bag: the offline runner (see include/pointwise_lio/ros/offline_runner.hpp).
#include "pointwise_lio/ros/offline_runner.hpp"

int main(int argc, char** argv) { return pointwise_lio::ros1::runBagMain(argc, argv); }
