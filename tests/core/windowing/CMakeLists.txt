# Tests of core/windowing (nicobench_add_test).
