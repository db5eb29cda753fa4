add_executable(nicobench
  bench_command.cc
  codebook_command.cc
  compare_command.cc
  field_options.cc
  esn_command.cc
  esn_inputs_loader.cc
  features_command.cc
  generate_command.cc
  imagine_command.cc
  main.cc
  option_checks.cc
  report_command.cc
  reproduce_command.cc
  snapshot_command.cc
  som_command.cc
  study_command.cc
  subcommands.cc
  successor_command.cc)
nicobench_target_defaults(nicobench)
target_link_libraries(nicobench PRIVATE
  nicobench::core nicobench::datasets nicobench::sim nicobench::pipeline nicobench::report
  nicobench::render nicobench::study nicobench::distributed nlohmann_json::nlohmann_json
  CLI11::CLI11)
