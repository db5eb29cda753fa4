# Tests of core/features (nicobench_add_test).
