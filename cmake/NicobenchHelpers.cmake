# Shared settings for the project's own targets (never applied to dependencies).
function(nicobench_target_defaults target)
  set_property(GLOBAL APPEND PROPERTY NICOBENCH_TARGETS ${target})  # for precompiled headers
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  if(NICOBENCH_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false "may be used uninitialized" inside std::regex and std::function
    # once the sanitizers instrument them.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(NICOBENCH_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    target_compile_options(${target} PRIVATE -march=${NICOBENCH_ARCH})
  endif()
  # One layer owns the cores: our OpenMP loops, not Eigen's internal threading.
  target_compile_definitions(${target} PRIVATE EIGEN_DONT_PARALLELIZE)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# nicobench_add_test(NAME SOURCES a.cc b.cc LIBS x y [TIMEOUT s])
# One GoogleTest binary; every TEST becomes a ctest entry.
function(nicobench_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  nicobench_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# nicobench_add_benchmark(NAME SOURCES a.cc LIBS x y)
# A Google Benchmark binary; it also runs as a ctest smoke test with a tiny min time.
function(nicobench_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT NICOBENCH_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  nicobench_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  if(NICOBENCH_BUILD_TESTS)
    add_test(NAME smoke.${name}
             COMMAND ${name} --benchmark_min_time=0.001 --benchmark_repetitions=1
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(smoke.${name} PROPERTIES TIMEOUT 300 LABELS smoke)
  endif()
endfunction()
