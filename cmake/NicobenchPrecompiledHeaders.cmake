# Precompiled headers for the heavy third-party headers. Parsing Eigen/Dense and
# nlohmann/json.hpp costs seconds per translation unit, gtest and CLI11 more; each is
# compiled once here, in a host target, and reused (REUSE_FROM) by every target whose
# flags match. All of our targets share nicobench_target_defaults and link nicobench::core
# (Eigen, OpenMP), so three hosts serve them: libraries and benchmarks, tests (+ gtest),
# and the nicobench executable (+ CLI11, only it includes CLI11).
#
# With ccache the PCH is hashed like any other included file; ccache needs
# sloppiness=pch_defines,time_macros for it (set where the launcher is configured).

set(NICOBENCH_PCH_HEADERS
  <algorithm> <array> <cmath> <cstdint> <filesystem> <functional> <map> <memory> <optional>
  <sstream> <string> <string_view> <vector>
  <Eigen/Dense> <nlohmann/json.hpp>)

function(nicobench_pch_host name)
  cmake_parse_arguments(ARG "" "" "HEADERS;LIBS" ${ARGN})
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.cc "// Host of the precompiled header.\n")
  add_library(${name} STATIC ${CMAKE_CURRENT_BINARY_DIR}/${name}.cc)
  nicobench_target_defaults(${name})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX
                        nlohmann_json::nlohmann_json ${ARG_LIBS})
  target_precompile_headers(${name} PRIVATE ${NICOBENCH_PCH_HEADERS} ${ARG_HEADERS})
endfunction()

# Reuses a host's PCH in every target recorded by nicobench_target_defaults that links one
# of our libraries (a target without Eigen cannot read the header if the PCH is refused).
function(nicobench_precompile_headers)
  if(NOT NICOBENCH_PCH)
    return()
  endif()
  get_property(targets GLOBAL PROPERTY NICOBENCH_TARGETS)
  nicobench_pch_host(nicobench_pch_lib)
  if(NICOBENCH_BUILD_TESTS)
    nicobench_pch_host(nicobench_pch_test HEADERS <gtest/gtest.h> LIBS GTest::gtest)
  endif()
  foreach(target IN LISTS targets)
    if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # ccache's preprocessor mode (a direct-mode miss) needs the PCH named in its output.
      target_compile_options(${target} PRIVATE -fpch-preprocess)
    endif()
    get_target_property(libs ${target} LINK_LIBRARIES)
    if(NOT target STREQUAL "nicobench_core" AND NOT "${libs}" MATCHES "nicobench(::|_)")
      continue()
    endif()
    if(target STREQUAL "nicobench")
      target_precompile_headers(${target} PRIVATE ${NICOBENCH_PCH_HEADERS} <CLI/CLI.hpp>)
    elseif("${libs}" MATCHES "GTest::")
      target_precompile_headers(${target} REUSE_FROM nicobench_pch_test)
    else()
      target_precompile_headers(${target} REUSE_FROM nicobench_pch_lib)
    endif()
  endforeach()
endfunction()
