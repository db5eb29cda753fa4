# core/som: sources are listed here with target_sources(nicobench_core PRIVATE ...).
target_sources(nicobench_core PRIVATE
  batch_trainer.cc
  bmu_search.cc
  grid_search.cc
  online_trainer.cc
  som_config.cc
  som_init.cc
  som_map.cc
  som_trainer.cc)
