# core/windowing: sources are listed here with target_sources(nicobench_core PRIVATE ...).
target_sources(nicobench_core PRIVATE
  standardizer.cc
  windowing.cc)
