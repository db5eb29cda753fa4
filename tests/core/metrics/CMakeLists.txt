# Tests of core/metrics (nicobench_add_test).
nicobench_add_test(som_metrics_test SOURCES som_metrics_test.cc LIBS nicobench::core)
