# ROS adapter library, nodelet, node, offline runner and simulator CLI.
# (Filled in by the ROS interface work.)
