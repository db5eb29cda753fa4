# core/metrics: sources are listed here with target_sources(nicobench_core PRIVATE ...).
target_sources(nicobench_core PRIVATE
  som_metrics.cc)
