# ROS-free back-end library (keyframes, Scan Context, ICP, loop detection, Ceres pose graph,
# GPS to ENU), its unit tests (test/unit/backend) and its tests on simulated runs
# (test/backend, with the simulator).
find_package(Ceres REQUIRED)

file(GLOB PWLIO_BACKEND_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/backend/*.cpp)
if(PWLIO_BACKEND_SOURCES)
  add_library(pointwise_lio_backend ${PWLIO_BACKEND_SOURCES})
  target_include_directories(pointwise_lio_backend PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_include_directories(pointwise_lio_backend SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(pointwise_lio_backend PUBLIC pointwise_lio_core Eigen3::Eigen
    Threads::Threads PRIVATE Ceres::ceres ${GeographicLib_LIBRARIES})
  set_target_properties(pointwise_lio_backend PROPERTIES POSITION_INDEPENDENT_CODE ON)
  pwlio_target_warnings(pointwise_lio_backend)

  pwlio_add_gtests_in(test/unit/backend test_backend LIBS pointwise_lio_backend)
  if(TARGET pointwise_lio_sim)
    pwlio_add_gtests_in(test/backend test_backend_sim LIBS pointwise_lio_backend pointwise_lio_sim)
  endif()
endif()
