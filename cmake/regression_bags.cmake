# Bag regression suite (catkin only): the cases of test/regression/bag_cases.yaml written as bags
# by `simulate`, replayed through the offline runner's library and compared with
# test/regression/baseline.yaml (docs/REGRESSION.md). Recordings are cached in
# <build>/regression_bags (override: PWLIO_BAG_CACHE), keyed by their simulate options and the
# simulator's bytes. `regression_bag` links one case's recording into a folder (the live rostest).
if(NOT CATKIN_ENABLE_TESTING OR NOT TARGET simulate OR NOT TARGET pointwise_lio_ros)
  return()
endif()

set(PWLIO_BAGS_DIR ${PROJECT_SOURCE_DIR}/test/regression/bags)
set(PWLIO_BAG_CACHE_DIR ${CMAKE_CURRENT_BINARY_DIR}/regression_bags)
add_library(pwlio_regression_bags STATIC EXCLUDE_FROM_ALL
  ${PWLIO_BAGS_DIR}/bag_cases.cpp ${PWLIO_BAGS_DIR}/recording_cache.cpp
  ${PWLIO_BAGS_DIR}/case_run.cpp ${PWLIO_BAGS_DIR}/baseline.cpp)
target_include_directories(pwlio_regression_bags PUBLIC ${PWLIO_BAGS_DIR} ${PROJECT_SOURCE_DIR}/test/common)
target_link_libraries(pwlio_regression_bags PUBLIC pointwise_lio_ros ${PWLIO_YAML_LIB})
target_compile_definitions(pwlio_regression_bags PRIVATE
  PWLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PWLIO_BAG_CACHE_DIR="${PWLIO_BAG_CACHE_DIR}"
  PWLIO_SIMULATE_BIN="$<TARGET_FILE:simulate>"
  PWLIO_SIM_LIBRARY="$<TARGET_FILE:pointwise_lio_sim>"
  PWLIO_SIM_ROS_LIBRARY="$<TARGET_FILE:pointwise_lio_sim_ros>")
add_dependencies(pwlio_regression_bags simulate)
pwlio_target_warnings(pwlio_regression_bags)

add_executable(regression_bag EXCLUDE_FROM_ALL ${PWLIO_BAGS_DIR}/regression_bag_main.cpp)
target_link_libraries(regression_bag PRIVATE pwlio_regression_bags)
pwlio_target_warnings(regression_bag)
add_dependencies(tests regression_bag)

pwlio_add_gtest(test_regression_bag_suite_test SOURCES ${PWLIO_BAGS_DIR}/bag_suite_test.cpp
                LIBS pwlio_regression_bags)

# The live path once: the `live` case of bag_cases.yaml through roslaunch + rosbag play
# (test/ros/bag_live.test), its recording linked by regression_bag at build time of `tests`.
add_executable(test_bag_live EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/test/ros/bag_live_check.cpp)
target_include_directories(test_bag_live SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
target_include_directories(test_bag_live PRIVATE ${PWLIO_BAGS_DIR} ${PROJECT_SOURCE_DIR}/test/common)
target_link_libraries(test_bag_live PRIVATE pointwise_lio_ros ${catkin_LIBRARIES}
  ${GTEST_LIBRARIES} ${PWLIO_YAML_LIB})
set_target_properties(test_bag_live PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PWLIO_TEST_BIN})
pwlio_target_warnings(test_bag_live)
add_dependencies(tests test_bag_live)
set(PWLIO_LIVE_RECORDING ${PWLIO_BAG_CACHE_DIR}/live)
add_custom_command(OUTPUT ${PWLIO_LIVE_RECORDING}/case.txt
  COMMAND regression_bag --live --link ${PWLIO_LIVE_RECORDING}
  DEPENDS regression_bag simulate ${PROJECT_SOURCE_DIR}/test/regression/bag_cases.yaml
  COMMENT "Linking the recording of the live bag regression case")
add_custom_target(pwlio_live_recording DEPENDS ${PWLIO_LIVE_RECORDING}/case.txt)
add_dependencies(tests pwlio_live_recording)
add_rostest(${PROJECT_SOURCE_DIR}/test/ros/bag_live.test ARGS recording:=${PWLIO_LIVE_RECORDING}
  DEPENDENCIES test_bag_live pwlio_live_recording lio_node)
