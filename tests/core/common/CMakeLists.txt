nicobench_add_test(core_common_test
  SOURCES
    check_test.cc
    output_file_test.cc
    parallelism_test.cc
    progress_test.cc
    random_test.cc
  LIBS nicobench::core)
