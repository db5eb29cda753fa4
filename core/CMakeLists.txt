# nicobench::core - Eigen and OpenMP only; never ODE, HDF5 or Google Benchmark.
add_library(nicobench_core STATIC
  common/build_info.cc
  common/check.cc
  common/input_file.cc
  common/interrupt_cleanup.cc
  common/isa.cc
  common/memory_estimate.cc
  common/output_file.cc
  common/parallelism.cc
  common/progress.cc
  common/random.cc
  common/run_directory.cc
  common/sequence_share.cc
  common/utf8_text.cc)
add_library(nicobench::core ALIAS nicobench_core)
nicobench_target_defaults(nicobench_core)
target_link_libraries(nicobench_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_definitions(nicobench_core PRIVATE NICOBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The build's provenance (git commit, source tree hashes), written at configure time and
# refreshed before every build; the header changes only when HEAD or the tree state does.
find_package(Git QUIET)
set(NICOBENCH_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated CACHE INTERNAL "")
set(NICOBENCH_GIT_INFO_ARGS
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUTPUT=${NICOBENCH_GENERATED_DIR}/core/common/git_info.h
    -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/common/git_info.h.in
    -DTREE_PATHS=sim,datasets,core/common,cmake,core,bench/pipeline,bench/configs,bench/study/study_unit.cc,bench/study/ablation.cc
    -DGIT=${GIT_EXECUTABLE}
    -P ${PROJECT_SOURCE_DIR}/cmake/NicobenchGitInfo.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${NICOBENCH_GIT_INFO_ARGS} COMMAND_ERROR_IS_FATAL ANY)
add_custom_target(nicobench_git_info
  COMMAND ${CMAKE_COMMAND} ${NICOBENCH_GIT_INFO_ARGS}
  BYPRODUCTS ${NICOBENCH_GENERATED_DIR}/core/common/git_info.h
  VERBATIM)
add_dependencies(nicobench_core nicobench_git_info)
target_include_directories(nicobench_core PRIVATE ${NICOBENCH_GENERATED_DIR})

# Each module adds its sources with target_sources(nicobench_core PRIVATE ...).
add_subdirectory(features)
add_subdirectory(windowing)
add_subdirectory(som)
add_subdirectory(esn)
add_subdirectory(metrics)
add_subdirectory(stats)
add_subdirectory(distributed)
