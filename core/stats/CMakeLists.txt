# nicobench::stats - intervals and paired tests over seeds (core: Eigen-free, std only).
add_library(nicobench_stats STATIC
  paired_test.cc
  sample_summary.cc
  student_t.cc)
add_library(nicobench::stats ALIAS nicobench_stats)
nicobench_target_defaults(nicobench_stats)
target_link_libraries(nicobench_stats PUBLIC nicobench::core)
