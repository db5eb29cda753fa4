# nicobench::pipeline - the stages tied together for 'reproduce' and 'bench'.
add_library(nicobench_pipeline STATIC
  config_reader.cc
  reproduce_config.cc)
add_library(nicobench::pipeline ALIAS nicobench_pipeline)
nicobench_target_defaults(nicobench_pipeline)
target_link_libraries(nicobench_pipeline PUBLIC nicobench::core nlohmann_json::nlohmann_json)
