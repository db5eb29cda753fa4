# Tests of sim/ (nicobench_add_test).
