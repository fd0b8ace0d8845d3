# LioNode front ends: the nodelet plugin (declared in nodelet_plugins.xml) and the standalone
# node; launch file checks and the rostests of test/ros. LioNode itself is compiled into
# pointwise_lio_ros (cmake/ros.cmake globs src/ros/*.cpp).
add_library(pointwise_lio_nodelet ${PROJECT_SOURCE_DIR}/src/nodes/lio_nodelet.cpp)
target_link_libraries(pointwise_lio_nodelet PRIVATE pointwise_lio_ros ${catkin_LIBRARIES})
pwlio_target_warnings(pointwise_lio_nodelet)

add_executable(lio_node ${PROJECT_SOURCE_DIR}/src/nodes/lio_node_main.cpp)
target_link_libraries(lio_node PRIVATE pointwise_lio_ros ${catkin_LIBRARIES})
set_target_properties(lio_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
pwlio_target_warnings(lio_node)

install(TARGETS pointwise_lio_nodelet lio_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES ${PROJECT_SOURCE_DIR}/nodelet_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/launch ${PROJECT_SOURCE_DIR}/config
  ${PROJECT_SOURCE_DIR}/rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # (rostests added below)
endif()
