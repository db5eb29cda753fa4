# core/som: sources are listed here with target_sources(nicobench_core PRIVATE ...).
target_sources(nicobench_core PRIVATE
  batch_trainer.cc
  bmu_search.cc
  grid_search.cc
  online_kernels_v3.cc
  online_trainer.cc
  som_config.cc
  som_init.cc
  som_map.cc
  som_trainer.cc)

# The AVX-512 copy of the online trainer's kernels (online_kernels.h), built like the ESN's
# (core/esn/CMakeLists.txt, which defines NICOBENCH_HAVE_V4_KERNELS under this condition).
if(NICOBENCH_ARCH STREQUAL "x86-64-v3" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64"
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(nicobench_core PRIVATE online_kernels_v4.cc)
  set_source_files_properties(online_kernels_v4.cc TARGET_DIRECTORY nicobench_core PROPERTIES
    COMPILE_OPTIONS "-march=x86-64-v4" SKIP_PRECOMPILE_HEADERS ON)
endif()
