# nicobench::pipeline - the stages tied together for 'reproduce' and 'bench'.
add_library(nicobench_pipeline STATIC
  config_reader.cc
  feature_stage.cc
  reproduce.cc
  reproduce_config.cc
  som_stage.cc)
# ESN stage (issue 7)
target_sources(nicobench_pipeline PRIVATE esn_grid.cc esn_stage.cc)
# nicobench bench: per-stage throughput (issue 8)
target_sources(nicobench_pipeline PRIVATE stage_bench.cc)
add_library(nicobench::pipeline ALIAS nicobench_pipeline)
nicobench_target_defaults(nicobench_pipeline)
target_link_libraries(nicobench_pipeline PUBLIC nicobench::core nlohmann_json::nlohmann_json)
target_link_libraries(nicobench_pipeline PUBLIC nicobench::datasets nicobench::sim nicobench::render
  nicobench::report)
