<library path="lib/libpointwise_lio_nodelet">
  <class name="pointwise_lio/LioNodelet" type="pointwise_lio::ros1::LioNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Point-wise LiDAR-inertial odometry (same class as the standalone node).</description>
  </class>
</library>
