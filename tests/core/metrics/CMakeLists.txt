# Tests of core/metrics (nicobench_add_test).
