# ROS-free regression tests: the Pipeline on simulated recordings, with accuracy thresholds.
# Each test_regression_<name> runs in well under a minute of CPU.
if(TARGET pointwise_lio_sim)
  file(GLOB PWLIO_REGRESSION_TESTS CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/test/regression/*_test.cpp)
  foreach(file ${PWLIO_REGRESSION_TESTS})
    get_filename_component(stem ${file} NAME_WE)
    pwlio_add_gtest(test_regression_${stem} SOURCES ${file} LIBS pointwise_lio_sim)
  endforeach()
endif()

# Whole-pipeline benchmark on simulated runs (prints figures; not a test).
if(TARGET pointwise_lio_sim AND PWLIO_BENCHMARKS)
  add_executable(bench_pipeline_sim ${PROJECT_SOURCE_DIR}/test/regression/pipeline_bench.cpp)
  target_link_libraries(bench_pipeline_sim PRIVATE pointwise_lio_sim)
  pwlio_target_warnings(bench_pipeline_sim)
endif()
