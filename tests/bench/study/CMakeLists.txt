# Tests of bench/study (nicobench_add_test).
nicobench_add_test(bench_study_test
  SOURCES
    ablation_test.cc
    study_analysis_test.cc
  LIBS nicobench::study)
