cmake_minimum_required(VERSION 3.16)
project(pointwise_lio LANGUAGES CXX)

# Two ways to build:
#  - as a catkin package (the default; what scripts/setup does), everything;
#  - with -DPWLIO_CORE_ONLY=ON as a plain CMake project: only the ROS-free libraries
#    (core, sim) and their gtests, no ROS needed.
option(PWLIO_CORE_ONLY "Build only the ROS-free libraries and their unit tests" OFF)
option(PWLIO_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(PWLIO_BENCHMARKS "Build the benchmark executables" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(OpenMP)
# GeographicLib (the simulator's GPS fixes, the back-end's local ENU frame): Debian's
# libgeographiclib-dev ships FindGeographicLib.cmake outside CMake's default module path.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

include(cmake/helpers.cmake)

if(NOT PWLIO_CORE_ONLY)
  include(cmake/ros_deps.cmake)
else()
  enable_testing()
  find_package(GTest REQUIRED)
endif()

include(cmake/core.cmake)         # pointwise_lio_core + its unit tests and benchmarks
include(cmake/sim.cmake)          # pointwise_lio_sim (+ the simulate CLI under catkin)
include(cmake/backend.cmake)      # pointwise_lio_backend: loop closure + pose graph (Ceres)
include(cmake/regression.cmake OPTIONAL)  # ROS-free regression tests on simulated runs
# Estimator tests on simulated runs (online extrinsic, moving start): core + simulator, no ROS.
if(TARGET pointwise_lio_sim)
  pwlio_add_gtests_in(test/estimator test_estimator LIBS pointwise_lio_sim)
endif()
if(NOT PWLIO_CORE_ONLY)
  include(cmake/ros.cmake)        # pointwise_lio_ros adapters + the offline runner
  include(cmake/node.cmake OPTIONAL)  # LioNode: nodelet, node, launch checks, rostests
  include(cmake/regression_bags.cmake)  # bag regression suite + the live bag rostest
endif()
