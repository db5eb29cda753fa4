# core/esn: sources are listed here with target_sources(nicobench_core PRIVATE ...).
target_sources(nicobench_core PRIVATE
  context.cc
  esn_inputs.cc
  fixed_order_product.cc
  imagination.cc
  phase_evaluation.cc
  phase_recognizer.cc
  prediction_statistics.cc
  primitive_prediction.cc
  primitive_stream.cc
  reservoir.cc
  reservoir_config.cc
  ridge_readout.cc
  simd_kernels_v3.cc
  state_collection.cc
  successor_readout.cc)

# The AVX-512 copy of the dispatched kernels (simd_kernels.h): built for x86-64-v4 on top of
# the x86-64-v3 build, and chosen at run time only on a CPU that has AVX-512.
if(NICOBENCH_ARCH STREQUAL "x86-64-v3" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64"
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(nicobench_core PRIVATE simd_kernels_v4.cc)
  # The later -march wins; the precompiled header (built for v3) must not be used here.
  set_source_files_properties(simd_kernels_v4.cc TARGET_DIRECTORY nicobench_core PROPERTIES
    COMPILE_OPTIONS "-march=x86-64-v4" SKIP_PRECOMPILE_HEADERS ON)
  target_compile_definitions(nicobench_core PUBLIC NICOBENCH_HAVE_V4_KERNELS)
endif()
