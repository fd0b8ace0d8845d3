# Per-target warnings: never touch the global flags.
function(pwlio_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(PWLIO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# pwlio_add_gtest(NAME SOURCES... LIBS libs...)
# One gtest executable; under catkin it is registered with catkin_add_gtest (so that
# `catkin_make run_tests` writes its XML), in core-only mode with plain add_test.
function(pwlio_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(PWLIO_CORE_ONLY)
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARG_LIBS})
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    catkin_add_gtest(${name} ${ARG_SOURCES} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(TARGET ${name})
      # catkin_add_gtest links gtest but not its main(): add the gtest_main that catkin built
      # from /usr/src/googletest (or the system one).
      if(TARGET gtest_main)
        target_link_libraries(${name} gtest_main)
      elseif(TARGET GTest::gtest_main)
        target_link_libraries(${name} GTest::gtest_main)
      endif()
      target_link_libraries(${name} ${ARG_LIBS})
    endif()
  endif()
  if(TARGET ${name})
    pwlio_target_warnings(${name})
    target_compile_definitions(${name} PRIVATE
      PWLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # test/common: headers every test may use (real_data.hpp: the shared real recordings).
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test/common)
  endif()
endfunction()

# One gtest executable per test/unit/<part>/*_test.cpp file.
function(pwlio_add_gtests_in dir prefix)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB test_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(file ${test_files})
    get_filename_component(stem ${file} NAME_WE)
    pwlio_add_gtest(${prefix}_${stem} SOURCES ${file} LIBS ${ARG_LIBS})
  endforeach()
endfunction()
