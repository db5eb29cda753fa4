# nicobench::pipeline - the stages tied together for 'reproduce' and 'bench'.
add_library(nicobench_pipeline STATIC
  bench_slice.cc
  config_reader.cc
  distributed_esn.cc
  distributed_esn_grid.cc
  distributed_features.cc
  distributed_som.cc
  esn_grid.cc
  esn_model_header.cc
  esn_stage.cc
  esn_team_plan.cc
  prediction_stage.cc
  feature_selection_mode.cc
  feature_stage.cc
  machine_peaks.cc
  memory_high_water.cc
  reproduce.cc
  reproduce_config.cc
  run_report.cc
  som_stage.cc
  stage_bench.cc
  stage_configs.cc)
add_library(nicobench::pipeline ALIAS nicobench_pipeline)
nicobench_target_defaults(nicobench_pipeline)
target_link_libraries(nicobench_pipeline PUBLIC nicobench::core nicobench::distributed
  nlohmann_json::nlohmann_json)
target_link_libraries(nicobench_pipeline PUBLIC nicobench::datasets nicobench::sim nicobench::render
  nicobench::report)
# Google Benchmark times the stages (stage_bench.cc).
target_link_libraries(nicobench_pipeline PRIVATE benchmark::benchmark)
