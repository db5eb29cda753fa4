nicobench_add_test(bench_cli_test
  SOURCES cli/cli_test.cc
  LIBS nicobench::core)
target_compile_definitions(bench_cli_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_cli_test nicobench)

nicobench_add_test(bench_pipeline_test
  SOURCES pipeline/reproduce_config_test.cc
  LIBS nicobench::pipeline)
add_subdirectory(report)
