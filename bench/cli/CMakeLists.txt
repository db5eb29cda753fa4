add_executable(nicobench
  generate_command.cc
  main.cc
  subcommands.cc)
nicobench_target_defaults(nicobench)
target_link_libraries(nicobench PRIVATE nicobench::core CLI11::CLI11)
# generate (issue 4)
target_link_libraries(nicobench PRIVATE nicobench::sim nicobench::datasets)
