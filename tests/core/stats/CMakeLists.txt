# Tests of core/stats (nicobench_add_test).
nicobench_add_test(core_stats_test
  SOURCES
    paired_test_test.cc
    sample_summary_test.cc
    student_t_test.cc
  LIBS nicobench::stats)
