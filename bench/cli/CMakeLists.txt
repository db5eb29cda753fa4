add_executable(nicobench
  main.cc
  snapshot_command.cc
  subcommands.cc)
nicobench_target_defaults(nicobench)
target_link_libraries(nicobench PRIVATE nicobench::core CLI11::CLI11)
target_link_libraries(nicobench PRIVATE nicobench::render nlohmann_json::nlohmann_json)  # snapshot
