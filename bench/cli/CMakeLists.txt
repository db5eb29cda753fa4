add_executable(nicobench
  features_command.cc
  main.cc
  snapshot_command.cc
  subcommands.cc)
# ESN stage (issue 7)
target_sources(nicobench PRIVATE esn_command.cc)
target_link_libraries(nicobench PRIVATE nicobench::pipeline nicobench::datasets)
nicobench_target_defaults(nicobench)
target_link_libraries(nicobench PRIVATE nicobench::core CLI11::CLI11)
target_link_libraries(nicobench PRIVATE nicobench::render nlohmann_json::nlohmann_json)  # snapshot
target_link_libraries(nicobench PRIVATE nicobench::pipeline nicobench::report)
