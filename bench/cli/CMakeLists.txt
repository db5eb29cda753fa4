add_executable(nicobench
  main.cc
  subcommands.cc)
nicobench_target_defaults(nicobench)
target_link_libraries(nicobench PRIVATE nicobench::core CLI11::CLI11)
