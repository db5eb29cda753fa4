# Tests of core/esn (nicobench_add_test).
