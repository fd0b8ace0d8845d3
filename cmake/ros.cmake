# ROS adapter library (message adapters, parameter loading, file writers, offline runner and the
# node engineer's LioNode, all from src/ros/*.cpp), the run_bag executable and the ROS unit tests
# (gtests that need no ROS master).
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp)
  set(PWLIO_YAML_LIB yaml-cpp)
else()
  set(PWLIO_YAML_LIB ${YAML_CPP_LIBRARIES})
endif()

file(GLOB PWLIO_ROS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ros/*.cpp)
add_library(pointwise_lio_ros ${PWLIO_ROS_SOURCES})
target_include_directories(pointwise_lio_ros PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(pointwise_lio_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(pointwise_lio_ros PUBLIC pointwise_lio_core pointwise_lio_backend
  ${catkin_LIBRARIES} ${PWLIO_YAML_LIB})
add_dependencies(pointwise_lio_ros ${catkin_EXPORTED_TARGETS}
  ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(pointwise_lio_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
pwlio_target_warnings(pointwise_lio_ros)

add_executable(run_bag ${PROJECT_SOURCE_DIR}/src/nodes/offline_runner.cpp)
target_link_libraries(run_bag PRIVATE pointwise_lio_ros)
set_target_properties(run_bag PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
pwlio_target_warnings(run_bag)
install(TARGETS pointwise_lio_ros run_bag
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ROS unit tests: one gtest per test/unit/ros/*_test.cpp. PCL only in the file writer test,
# which loads the written PCD back with pcl::io::loadPCDFile.
if(CATKIN_ENABLE_TESTING)
  pwlio_add_gtests_in(test/unit/ros test_ros LIBS pointwise_lio_ros)
  if(TARGET test_ros_file_io_test)
    find_package(PCL REQUIRED COMPONENTS common io)
    target_include_directories(test_ros_file_io_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(test_ros_file_io_test ${PCL_LIBRARIES})
  endif()
endif()

# Benchmarks of the adapters (print figures; not tests).
if(PWLIO_BENCHMARKS)
  file(GLOB PWLIO_ROS_BENCHES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/benchmark/ros/*.cpp)
  foreach(file ${PWLIO_ROS_BENCHES})
    get_filename_component(stem ${file} NAME_WE)
    string(REGEX REPLACE "_bench$" "" name ${stem})
    add_executable(bench_${name} ${file})
    target_link_libraries(bench_${name} PRIVATE pointwise_lio_ros)
    set_target_properties(bench_${name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
    pwlio_target_warnings(bench_${name})
  endforeach()
endif()
