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
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  file(GLOB PWLIO_LAUNCH_FILES ${PROJECT_SOURCE_DIR}/launch/*.launch)
  foreach(launch_file ${PWLIO_LAUNCH_FILES})
    roslaunch_add_file_check(${launch_file} USE_TEST_DEPENDENCIES)
  endforeach()

  # Master-free unit tests of the node's parts (queue, conversions, NodeConfig).
  pwlio_add_gtests_in(test/ros test_node LIBS pointwise_lio_ros)

  # rostests: the synthetic recording is written at build time of the `tests` target.
  set(PWLIO_TEST_BIN ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_executable(make_test_bag EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/test/ros/make_test_bag.cpp)
  target_link_libraries(make_test_bag PRIVATE pointwise_lio_ros ${catkin_LIBRARIES})
  set(PWLIO_TEST_BAG ${CMAKE_CURRENT_BINARY_DIR}/test_data/synthetic.bag)
  add_custom_command(OUTPUT ${PWLIO_TEST_BAG}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/test_data
    COMMAND make_test_bag ${PWLIO_TEST_BAG} --duration 8
    DEPENDS make_test_bag COMMENT "Writing the synthetic test recording")
  add_custom_target(pwlio_test_bag DEPENDS ${PWLIO_TEST_BAG})
  # The same recording with NavSatFix on /gps/fix (the back-end rostest).
  set(PWLIO_TEST_GPS_BAG ${CMAKE_CURRENT_BINARY_DIR}/test_data/synthetic_gps.bag)
  add_custom_command(OUTPUT ${PWLIO_TEST_GPS_BAG}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/test_data
    COMMAND make_test_bag ${PWLIO_TEST_GPS_BAG} --duration 8 --gps
    DEPENDS make_test_bag COMMENT "Writing the synthetic test recording with GPS")
  add_custom_target(pwlio_test_gps_bag DEPENDS ${PWLIO_TEST_GPS_BAG})

  set(PWLIO_ROS_CHECKERS node_outputs node_tf bad_input shutdown_save node_backend)
  foreach(checker ${PWLIO_ROS_CHECKERS})
    add_executable(test_${checker} EXCLUDE_FROM_ALL
      ${PROJECT_SOURCE_DIR}/test/ros/${checker}_check.cpp)
    target_include_directories(test_${checker} SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
    target_link_libraries(test_${checker} PRIVATE pointwise_lio_ros ${catkin_LIBRARIES}
      ${GTEST_LIBRARIES})
    set_target_properties(test_${checker} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PWLIO_TEST_BIN})
    pwlio_target_warnings(test_${checker})
    add_dependencies(tests test_${checker})
  endforeach()
  add_dependencies(tests pwlio_test_bag)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/node.test ARGS bag:=${PWLIO_TEST_BAG}
    DEPENDENCIES test_node_outputs pwlio_test_bag lio_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/nodelet.test ARGS bag:=${PWLIO_TEST_BAG}
    DEPENDENCIES test_node_outputs pwlio_test_bag pointwise_lio_nodelet)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/node_tf.test ARGS bag:=${PWLIO_TEST_BAG}
    DEPENDENCIES test_node_tf pwlio_test_bag lio_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/shutdown_save.test ARGS bag:=${PWLIO_TEST_BAG}
    DEPENDENCIES test_shutdown_save pwlio_test_bag lio_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/bad_input.test
    DEPENDENCIES test_bad_input lio_node)
  add_dependencies(tests pwlio_test_gps_bag)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/node_backend.test ARGS bag:=${PWLIO_TEST_GPS_BAG}
    DEPENDENCIES test_node_backend pwlio_test_gps_bag lio_node)
endif()
