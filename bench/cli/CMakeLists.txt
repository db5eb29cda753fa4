add_executable(nicobench
  features_command.cc
  main.cc
  subcommands.cc)
nicobench_target_defaults(nicobench)
target_link_libraries(nicobench PRIVATE nicobench::core CLI11::CLI11)
target_link_libraries(nicobench PRIVATE nicobench::pipeline nicobench::report)
