# ROS-free estimator core: Eigen + the standard library only.
file(GLOB PWLIO_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.cpp)
add_library(pointwise_lio_core ${PWLIO_CORE_SOURCES})
target_include_directories(pointwise_lio_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(pointwise_lio_core PUBLIC Eigen3::Eigen Threads::Threads)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pointwise_lio_core PUBLIC OpenMP::OpenMP_CXX)
endif()
set_target_properties(pointwise_lio_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
pwlio_target_warnings(pointwise_lio_core)

pwlio_add_gtests_in(test/unit/core test_core LIBS pointwise_lio_core)

if(PWLIO_BENCHMARKS)
  file(GLOB PWLIO_CORE_BENCHES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/benchmark/core/*.cpp)
  foreach(file ${PWLIO_CORE_BENCHES})
    get_filename_component(stem ${file} NAME_WE)
    add_executable(bench_${stem} ${file})
    target_link_libraries(bench_${stem} PRIVATE pointwise_lio_core)
    pwlio_target_warnings(bench_${stem})
  endforeach()
endif()
