# core/features: sources are listed here with target_sources(nicobench_core PRIVATE ...).
target_sources(nicobench_core PRIVATE
  correlation.cc
  feature_selection.cc
  moments.cc
  ward_linkage.cc)
