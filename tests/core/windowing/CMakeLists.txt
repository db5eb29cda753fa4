# Tests of core/windowing (nicobench_add_test).
nicobench_add_test(core_windowing_test
  SOURCES
    standardizer_test.cc
    windowing_test.cc
  LIBS nicobench::core)
