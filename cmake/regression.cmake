# ROS-free regression tests: the Pipeline on simulated recordings, with accuracy thresholds.
# Each test_regression_<name> runs in well under a minute of CPU. yaml-cpp reads the shipped
# config/<setup>.yaml (setup_config.hpp), so the tests run the setups' own configurations.
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp)
  set(PWLIO_REGRESSION_YAML yaml-cpp)
else()
  set(PWLIO_REGRESSION_YAML ${YAML_CPP_LIBRARIES})
endif()
if(TARGET pointwise_lio_sim)
  file(GLOB PWLIO_REGRESSION_TESTS CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/test/regression/*_test.cpp)
  # backend_*_test.cpp: the pipeline with the back-end (cmake/backend.cmake is included first).
  foreach(file ${PWLIO_REGRESSION_TESTS})
    get_filename_component(stem ${file} NAME_WE)
    set(libs pointwise_lio_sim ${PWLIO_REGRESSION_YAML})
    if(stem MATCHES "^backend_")
      if(NOT TARGET pointwise_lio_backend)
        continue()
      endif()
      list(APPEND libs pointwise_lio_backend)
    endif()
    pwlio_add_gtest(test_regression_${stem} SOURCES ${file} LIBS ${libs})
  endforeach()
endif()

# Whole-pipeline benchmark on simulated runs (prints figures; not a test).
if(TARGET pointwise_lio_sim AND PWLIO_BENCHMARKS)
  add_executable(bench_pipeline_sim ${PROJECT_SOURCE_DIR}/test/regression/pipeline_bench.cpp)
  target_link_libraries(bench_pipeline_sim PRIVATE pointwise_lio_sim)
  pwlio_target_warnings(bench_pipeline_sim)
  target_include_directories(bench_pipeline_sim PRIVATE ${PROJECT_SOURCE_DIR}/test/common)  # rigid_alignment.hpp
  # Memory and map size over a long streamed run (simulateStream -> Pipeline), no ROS.
  add_executable(bench_long_run_sim ${PROJECT_SOURCE_DIR}/test/regression/long_run_bench.cpp)
  target_link_libraries(bench_long_run_sim PRIVATE pointwise_lio_sim ${PWLIO_REGRESSION_YAML})
  target_compile_definitions(bench_long_run_sim PRIVATE PWLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  pwlio_target_warnings(bench_long_run_sim)
  target_include_directories(bench_long_run_sim PRIVATE ${PROJECT_SOURCE_DIR}/test/common)  # rigid_alignment.hpp
  # Odometry drift on a long simulated loop (bench_loop_drift_sim scene=park ...).
  add_executable(bench_loop_drift_sim ${PROJECT_SOURCE_DIR}/test/regression/loop_drift_bench.cpp)
  target_link_libraries(bench_loop_drift_sim PRIVATE pointwise_lio_sim ${PWLIO_REGRESSION_YAML})
  target_compile_definitions(bench_loop_drift_sim PRIVATE PWLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET pointwise_lio_backend)  # backend=1: also the corrected trajectory
    target_link_libraries(bench_loop_drift_sim PRIVATE pointwise_lio_backend)
    target_compile_definitions(bench_loop_drift_sim PRIVATE PWLIO_HAVE_BACKEND)
  endif()
  pwlio_target_warnings(bench_loop_drift_sim)
  target_include_directories(bench_loop_drift_sim PRIVATE ${PROJECT_SOURCE_DIR}/test/common)  # rigid_alignment.hpp
endif()
