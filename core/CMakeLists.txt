# nicobench::core - Eigen and OpenMP only; never ODE, HDF5 or Google Benchmark.
add_library(nicobench_core STATIC
  common/build_info.cc
  common/check.cc
  common/input_file.cc
  common/interrupt_cleanup.cc
  common/memory_estimate.cc
  common/output_file.cc
  common/parallelism.cc
  common/progress.cc
  common/random.cc
  common/run_directory.cc)
add_library(nicobench::core ALIAS nicobench_core)
nicobench_target_defaults(nicobench_core)
target_link_libraries(nicobench_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_definitions(nicobench_core PRIVATE NICOBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Each module adds its sources with target_sources(nicobench_core PRIVATE ...).
add_subdirectory(features)
add_subdirectory(windowing)
add_subdirectory(som)
add_subdirectory(esn)
add_subdirectory(metrics)
add_subdirectory(stats)
