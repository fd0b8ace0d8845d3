# Standalone fuzzing build (no catkin): libFuzzer harnesses for the PointCloud2 adapter, the
# Livox CustomMsg parser and the YAML config loader, compiling the sources they exercise from
# src/ros and src/core directly against Debian's ROS 1 libraries under /usr.
#   cmake -S test/fuzz -B <build> -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build <build> -j2
# scripts/fuzz does this and runs every harness. Needs clang-14 and libclang-rt-14-dev.
cmake_minimum_required(VERSION 3.16)
project(pointwise_lio_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
endif()

get_filename_component(PWLIO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_library(TOPIC_TOOLS_LIB topic_tools REQUIRED)
find_library(ROSCPP_LIB roscpp REQUIRED)
find_library(ROSCPP_SERIALIZATION_LIB roscpp_serialization REQUIRED)
find_library(ROSTIME_LIB rostime REQUIRED)
find_library(CPP_COMMON_LIB cpp_common REQUIRED)

# ASan + UBSan everywhere; a UB report aborts (no recovery) so libFuzzer keeps the input.
set(PWLIO_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)

# The core (config validation calls into several core files): sanitizers, no coverage feedback,
# and -O0: only the validate() functions run here, and the Eigen-heavy core then compiles in a
# fraction of the -O2 time (it is rebuilt whenever a core header changes).
file(GLOB PWLIO_CORE_SOURCES CONFIGURE_DEPENDS ${PWLIO_ROOT}/src/core/*.cpp)
add_library(pwlio_fuzz_core STATIC ${PWLIO_CORE_SOURCES})
target_include_directories(pwlio_fuzz_core PUBLIC ${PWLIO_ROOT}/include)
target_compile_options(pwlio_fuzz_core PUBLIC ${PWLIO_SAN} PRIVATE -O0 -g1)
target_link_libraries(pwlio_fuzz_core PUBLIC Eigen3::Eigen)

# The code under test, instrumented for coverage (fuzzer-no-link) and the sanitizers.
add_library(pwlio_fuzz_targets STATIC
  ${PWLIO_ROOT}/src/ros/cloud_adapter.cpp
  ${PWLIO_ROOT}/src/ros/cloud_adapter_livox.cpp
  ${PWLIO_ROOT}/src/ros/cloud_fields.cpp
  ${PWLIO_ROOT}/src/ros/cloud_time.cpp
  ${PWLIO_ROOT}/src/ros/params.cpp
  ${PWLIO_ROOT}/src/ros/input_config.cpp
  ${PWLIO_ROOT}/src/ros/node_config.cpp)
target_include_directories(pwlio_fuzz_targets PUBLIC ${PWLIO_ROOT}/include)
target_compile_options(pwlio_fuzz_targets PUBLIC ${PWLIO_SAN} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(pwlio_fuzz_targets PUBLIC ${PWLIO_SAN})
target_link_libraries(pwlio_fuzz_targets PUBLIC pwlio_fuzz_core Eigen3::Eigen yaml-cpp ${TOPIC_TOOLS_LIB}
  ${ROSCPP_LIB} ${ROSCPP_SERIALIZATION_LIB} ${ROSTIME_LIB} ${CPP_COMMON_LIB})

# The unknown-key suggestion (edit distance against every known key) is compare-heavy: with
# comparison tracing it took 80% of fuzz_config's time (85 exec/s). Edge coverage stays on; key
# names are still learnt from the memcmp/strcmp interceptors.
set_source_files_properties(${PWLIO_ROOT}/src/ros/params.cpp PROPERTIES
  COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)

foreach(harness cloud livox config)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_compile_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${harness} PRIVATE pwlio_fuzz_targets)
endforeach()

# Writes the seed corpus (test/fuzz/corpus/{cloud,livox}); not a fuzzer.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE pwlio_fuzz_targets)
