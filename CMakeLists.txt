cmake_minimum_required(VERSION 3.25)
project(nicobench VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Benchmark suite rebuilding SOM+ESN phase recognition on a simulated NICO")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(NICOBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NICOBENCH_BUILD_BENCHMARKS "Build the Google Benchmark binaries in bench/micro" ON)
set(NICOBENCH_ARCH "x86-64-v3" CACHE STRING
    "-march value for our targets (fixed, not 'native', so results do not depend on the host)")
option(NICOBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NICOBENCH_FUZZ "Also build the libFuzzer binaries of tests/fuzz (clang; scripts/fuzz)" OFF)
option(NICOBENCH_CCACHE "Compile through ccache when it is installed" ON)
option(NICOBENCH_PCH "Precompile Eigen, nlohmann/json, gtest and CLI11 (cmake/NicobenchPrecompiledHeaders)" ON)

# ccache keyed on paths relative to the source tree, so clones and worktrees share hits.
find_program(NICOBENCH_CCACHE_PROGRAM ccache)
if(NICOBENCH_CCACHE AND NICOBENCH_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # pch_defines,time_macros: what ccache needs to cache compilations that use a PCH.
  set(CMAKE_CXX_COMPILER_LAUNCHER
      env CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      CCACHE_SLOPPINESS=pch_defines,time_macros ${NICOBENCH_CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(NicobenchDependencies)
include(NicobenchHelpers)
include(NicobenchPrecompiledHeaders)

if(NICOBENCH_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(sim)
add_subdirectory(bench)
if(NICOBENCH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
nicobench_precompile_headers()
