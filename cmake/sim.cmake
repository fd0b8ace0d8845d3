# ROS-free simulator library (scenes, trajectories, IMU and LiDAR models), its unit tests and,
# under catkin, the bag writer + `simulate` CLI and the tests that need ROS libraries.

# GPS fixes are converted to WGS84 with GeographicLib (found in CMakeLists.txt).

file(GLOB PWLIO_SIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sim/*.cpp)
if(PWLIO_SIM_SOURCES)
  add_library(pointwise_lio_sim ${PWLIO_SIM_SOURCES})
  target_include_directories(pointwise_lio_sim PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_include_directories(pointwise_lio_sim SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(pointwise_lio_sim PUBLIC pointwise_lio_core Eigen3::Eigen
    PRIVATE ${GeographicLib_LIBRARIES})
  set_target_properties(pointwise_lio_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
  pwlio_target_warnings(pointwise_lio_sim)
  # The GPS test checks the fixes with GeographicLib itself (a shared library under catkin does
  # not pass on its private link dependencies).
  pwlio_add_gtests_in(test/unit/sim test_sim LIBS pointwise_lio_sim ${GeographicLib_LIBRARIES})
endif()

if(NOT PWLIO_CORE_ONLY)
  # ROS-dependent part: the bag writer library and the CLI main (src/sim_ros).
  file(GLOB PWLIO_SIM_ROS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sim_ros/*.cpp)
  list(FILTER PWLIO_SIM_ROS_SOURCES EXCLUDE REGEX ".*/simulate_main\\.cpp$")
  set(PWLIO_SIM_ROS_LIBS ${catkin_LIBRARIES})
  if(PWLIO_SIM_ROS_SOURCES AND TARGET pointwise_lio_sim)
    add_library(pointwise_lio_sim_ros ${PWLIO_SIM_ROS_SOURCES})
    target_include_directories(pointwise_lio_sim_ros PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> ${catkin_INCLUDE_DIRS})
    target_link_libraries(pointwise_lio_sim_ros PUBLIC pointwise_lio_sim ${catkin_LIBRARIES})
    add_dependencies(pointwise_lio_sim_ros ${catkin_EXPORTED_TARGETS})
    pwlio_target_warnings(pointwise_lio_sim_ros)
    set(PWLIO_SIM_ROS_LIBS pointwise_lio_sim_ros)
    if(EXISTS ${PROJECT_SOURCE_DIR}/src/sim_ros/simulate_main.cpp)
      add_executable(simulate ${PROJECT_SOURCE_DIR}/src/sim_ros/simulate_main.cpp)
      target_link_libraries(simulate PRIVATE pointwise_lio_sim_ros)
      add_dependencies(simulate ${catkin_EXPORTED_TARGETS})
      pwlio_target_warnings(simulate)
      set_target_properties(simulate PROPERTIES
        RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
      install(TARGETS simulate RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
    endif()
  endif()

  # Plain gtests that need ROS libraries (rosbag, serialization) but no master.
  file(GLOB PWLIO_SIM_ROS_TESTS CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/test/unit/sim_ros/*_test.cpp)
  foreach(file ${PWLIO_SIM_ROS_TESTS})
    get_filename_component(stem ${file} NAME_WE)
    # pointwise_lio_ros (cmake/ros.cmake, defined later) for its parameter loader.
    pwlio_add_gtest(test_sim_ros_${stem} SOURCES ${file} LIBS ${PWLIO_SIM_ROS_LIBS}
                    pointwise_lio_ros)
    if(TARGET test_sim_ros_${stem})
      target_include_directories(test_sim_ros_${stem} PRIVATE
        ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
      add_dependencies(test_sim_ros_${stem} ${catkin_EXPORTED_TARGETS})
    endif()
  endforeach()
endif()
