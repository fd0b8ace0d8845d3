# ROS-free simulator library (scenes, trajectories, IMU and LiDAR models).
file(GLOB PWLIO_SIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sim/*.cpp)
if(PWLIO_SIM_SOURCES)
  add_library(pointwise_lio_sim ${PWLIO_SIM_SOURCES})
  target_include_directories(pointwise_lio_sim PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(pointwise_lio_sim PUBLIC pointwise_lio_core Eigen3::Eigen)
  set_target_properties(pointwise_lio_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
  pwlio_target_warnings(pointwise_lio_sim)
  pwlio_add_gtests_in(test/unit/sim test_sim LIBS pointwise_lio_sim)
endif()
